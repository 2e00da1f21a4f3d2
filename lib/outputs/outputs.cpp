#include "outputs.h"

#include <filesystem>
#include <stdexcept>

namespace nk {

// The table: one line per output, in staging order. X(name) is the writer write_<name>, defined in <name>.cpp.
#define NK_OUTPUTS(X) \
  X(cpp_headers)      \
  X(csv_tables)       \
  X(exr_tables)       \
  X(gpu)              \
  X(gltf)             \
  X(manifest)

#define NK_DECLARE_OUTPUT(name) void write_##name(StagedWrites&, const std::string&, const CompileResult&);
NK_OUTPUTS(NK_DECLARE_OUTPUT)
#undef NK_DECLARE_OUTPUT

namespace {

std::vector<Output>& table() {
#define NK_OUTPUT_ENTRY(name) Output{#name, write_##name},
  static std::vector<Output> t{NK_OUTPUTS(NK_OUTPUT_ENTRY)};
#undef NK_OUTPUT_ENTRY
  return t;
}

}  // namespace

const std::vector<Output>& output_table() { return table(); }

bool register_output(const Output& o) {
  for (const Output& t : table())
    if (t.name == o.name) throw std::logic_error("output '" + o.name + "' is registered twice");
  table().push_back(o);
  return true;
}

std::string depfile_text(const std::string& target, const std::vector<std::string>& inputs) {
  auto escape = [](const std::string& p) {
    std::string out;
    for (char c : p) {
      if (c == ' ' || c == '#') out += '\\';
      if (c == '$') out += '$';
      out += c;
    }
    return out;
  };
  std::string text = escape(target) + ":";
  for (const std::string& p : inputs)
    text += " \\\n  " + escape(std::filesystem::absolute(p).lexically_normal().string());
  return text + "\n";
}

StageTimes write_outputs(const CompileResult& r, const CompileSettings& s) {
  if (!r.failures.empty()) throw std::logic_error("write_outputs: the compile has failures; nothing is written");
  if (r.materials.empty()) throw std::runtime_error(s.out_dir + ": no materials to write");
  StageTimes times;
  StagedWrites files(s.out_dir);
  for (const Output& o : output_table()) {
    StageTimer t(times, "write " + o.name);
    o.write(files, s.out_dir, r);
  }
  StageTimer t(times, "write commit");
  files.commit();
  // The depfile lives elsewhere (the build folder): written after the outputs it describes.
  const std::string manifest = (std::filesystem::path(s.out_dir) / "manifest.json").string();
  if (!s.depfile.empty()) write_text_atomically(s.depfile, depfile_text(manifest, r.inputs));
  return times;
}

}  // namespace nk
