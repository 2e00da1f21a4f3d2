// `nkc compensation`: the table of what each multiple-scattering shortcut costs, for every metal of a
// compiled manifest (see compensation.h for the methods). Writes <out>/compensation.csv and
// <out>/compensation.md, prints a summary; the files do not depend on the thread count.
#pragma once
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace nk {

struct CompensationReportOptions {
  std::string manifest = "generated/manifest.json";
  std::string data_dir;                                 // first root of the data search path
  std::vector<double> r_values{0.25, 0.5, 0.75, 1.0};  // roughness r = √α, the rough tables' axis (not GGX α)
  int walks = 20000;
  std::string out = "out/compensation";
  int threads = 0;  // 0: all cores
};

// Returns the process exit code; throws on unreadable inputs.
int run_compensation(const CompensationReportOptions& o);
// Registers `compensation` and its options on `app` (nkc).
CLI::App* add_compensation_command(CLI::App& app, CompensationReportOptions& o);

}  // namespace nk
