// `sotbench trackers`: every registered tracker with its summary and parameters (default, type,
// unit, allowed values, meaning), as text or JSON (src/trackers/README.md).
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "src/app/command.hpp"
#include "src/trackers/registry.hpp"

namespace {

void run(bool json) {
  sot::trackers::register_builtin_trackers();
  const auto& specs = sot::trackers::registry().specs();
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
    for (const auto& [key, d] : params.items()) {
      std::cout << "  " << key << " = " << d["default"].dump();
      if (d.contains("unit")) std::cout << " [" << d["unit"].get<std::string>() << "]";
      std::cout << " (" << d["type"].get<std::string>();
      if (d.contains("allowed")) std::cout << "; " << d["allowed"].get<std::string>();
      std::cout << "): " << d["about"].get<std::string>() << "\n";
    }
  }
}

const sot::app::RegisterCommand kTrackers(
    "trackers", "List the registered trackers with their parameters, defaults, units and bounds", [](CLI::App& sub) {
      auto json = std::make_shared<bool>(false);
      sub.add_flag("--json", *json, "print JSON instead of text");
      sub.callback([json] { run(*json); });
    });

}  // namespace
