// nkc's emit stage: the table of outputs, and write_outputs, which stages every one of them into the output
// folder and swaps them in together (StagedWrites(folder): all or nothing, a user's other files kept).
//
// An output is one writer: it stages its files (directly in `dir`) and nothing else. Adding one is a file
// beside this one defining `void write_<name>(StagedWrites&, const std::string& dir, const CompileResult&)`
// and its line in the table (outputs.cpp: NK_OUTPUTS); CMake picks the file up.
#pragma once
#include <string>
#include <vector>

#include "atomic_file.h"
#include "compile_catalog.h"

namespace nk {

struct Output {
  std::string name;
  void (*write)(StagedWrites& files, const std::string& dir, const CompileResult& r);
};

// Every output, in the order write_outputs stages them: the table's, then any registered.
const std::vector<Output>& output_table();

// Adds an output from outside the table (a test's, a plug-in's); returns true, for use in a static
// initialiser: `const bool registered = nk::register_output({"name", write});`. Throws on a taken name.
bool register_output(const Output& o);

// Writes every output into s.out_dir, all or none; then, if asked, the depfile (s.depfile). Throws
// std::logic_error for a result with failures: a failed compile writes nothing. Returns the CPU seconds of each
// writer ("write <name>") and of the commit to disk ("write commit").
StageTimes write_outputs(const CompileResult& r, const CompileSettings& s);

// A Make/Ninja dependency file: `target` depends on every input (paths with spaces escaped).
std::string depfile_text(const std::string& target, const std::vector<std::string>& inputs);

}  // namespace nk
