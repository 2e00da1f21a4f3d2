// A test-only output, registered from this file alone (no other file knows it): write_outputs must write it
// with the table's own, in the same all-or-nothing set.
#include "outputs.h"

namespace {

void write_test_extra(nk::StagedWrites& files, const std::string& dir, const nk::CompileResult& r) {
  std::string names;
  for (const nk::CompiledMaterial& m : r.materials) names += m.entry.name + "\n";
  files.write_text(dir + "/extra.txt", names);
}

[[maybe_unused]] const bool registered = nk::register_output({"test_extra", write_test_extra});

}  // namespace
