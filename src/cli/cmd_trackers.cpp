// `sotbench trackers`: every registered tracker with its summary and parameters (default, type,
// unit, allowed values, meaning), as text or JSON (src/trackers/README.md).
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "src/cli/command.hpp"
#include "src/trackers/registry.hpp"

namespace {

// One line per parameter; a nested block (no "type": a schema block, e.g. p2p-style's
// search_region.Car) prints its members with the dotted key path.
void print_params(const nlohmann::ordered_json& params, const std::string& prefix) {
  for (const auto& [key, d] : params.items()) {
    if (!d.contains("type")) {
      print_params(d, prefix + key + ".");
      continue;
    }
    std::cout << "  " << prefix << key << " = " << d["default"].dump();
    if (d.contains("unit")) std::cout << " [" << d["unit"].get<std::string>() << "]";
    std::cout << " (" << d["type"].get<std::string>();
    if (d.contains("allowed")) std::cout << "; " << d["allowed"].get<std::string>();
    std::cout << "): " << d["about"].get<std::string>() << "\n";
  }
}

void run(bool json) {
  sot::trackers::register_builtin_trackers();
  const auto& specs = sot::trackers::registry().specs();
  const std::string learned = sot::trackers::learned_trackers_status();
  if (json) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& s : specs)
      out.push_back({{"name", s.name}, {"summary", s.summary}, {"uses_points", s.uses_points}, {"params", s.describe()}});
    std::cout << out.dump(2) << "\n";
    return;
  }
  for (const auto& s : specs) {
    std::cout << s.name << ": " << s.summary << (s.uses_points ? "" : " (uses no points)") << "\n";
    const nlohmann::ordered_json params = s.describe();
    if (params.empty()) std::cout << "  (no parameters)\n";
    print_params(params, "");
  }
  if (!learned.empty()) std::cout << "not registered: p2p-lite, m2track-lite (" << learned << ")\n";
}

const sot::cli::Command kTrackers{
    "trackers", "List the registered trackers with their parameters, defaults, units and bounds", [](CLI::App& sub) {
      auto json = std::make_shared<bool>(false);
      sub.add_flag("--json", *json, "print JSON instead of text");
      sub.callback([json] { run(*json); });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_trackers() { return kTrackers; }
