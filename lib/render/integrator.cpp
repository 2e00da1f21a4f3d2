#include "integrator.h"

#include <stdexcept>
#include <utility>

#include "bdpt.h"
#include "path_tracer.h"
#include "vcm.h"

namespace nkr {
namespace {

struct Entry {
  std::string name;
  IntegratorFactory make;
};

// Made on first use, so registrars in other files may run in any order of static initialisation.
std::vector<Entry>& registry() {
  static std::vector<Entry> entries{
      {"path", make_path_tracer},
      {"bdpt", [](const IntegratorSettings& s) { return make_bdpt(s, Strategies::all); }},
      {"path+light", [](const IntegratorSettings& s) { return make_bdpt(s, Strategies::path_and_light); }},
      {"vcm", [](const IntegratorSettings& s) { return make_vcm(s, VcmMode::vcm); }},
      {"vm", [](const IntegratorSettings& s) { return make_vcm(s, VcmMode::vm); }},
      {"bpt", [](const IntegratorSettings& s) { return make_vcm(s, VcmMode::bpt); }},
  };
  return entries;
}

}  // namespace

void register_integrator(const std::string& name, IntegratorFactory factory) {
  for (const Entry& e : registry())
    if (e.name == name) throw std::logic_error("integrator '" + name + "' registered twice");
  registry().push_back({name, std::move(factory)});
}

std::vector<std::string> integrator_names() {
  std::vector<std::string> names;
  for (const Entry& e : registry()) names.push_back(e.name);
  return names;
}

std::unique_ptr<Integrator> make_integrator(const IntegratorSettings& settings) {
  for (const Entry& e : registry())
    if (e.name == settings.name) return e.make(settings);
  std::string expected;
  const std::vector<std::string> names = integrator_names();
  for (size_t i = 0; i < names.size(); ++i)
    expected += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  throw std::invalid_argument("unknown integrator '" + settings.name + "': expected " + expected);
}

}  // namespace nkr
