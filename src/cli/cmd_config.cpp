// `sotbench config-defaults COMPONENT [--describe [--markdown]]`: the default parameters of a component as JSON
// that reads back to the same values (TrackEval's get_default_*_config), or described with their
// units, allowed values and meaning. Each component is one entry of the list below.
#include <functional>
#include <iostream>

#include "datasets/synth/config.hpp"
#include "src/cli/command.hpp"
#include "src/core/error.hpp"

namespace {

struct Component {
  const char* name;
  const char* what;
  std::function<nlohmann::json()> defaults;
  std::function<nlohmann::ordered_json()> describe;
};

const std::vector<Component>& components() {
  static const std::vector<Component> list = {
      {"generator", "a dataset generator preset (sotbench generate --preset-file)",
       [] { return sot::synth::to_json(sot::synth::GeneratorConfig{}); },
       [] { return sot::synth::generator_schema().describe(); }},
  };
  return list;
}

struct ConfigArgs {
  std::string component;
  bool describe = false, markdown = false;
};

std::string cell(const nlohmann::ordered_json& v) {
  std::string text = v.is_string() ? v.get<std::string>() : v.dump();
  std::string out;
  for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// A described component as Markdown: one table of its own parameters, then one per block.
void print_markdown(const nlohmann::ordered_json& described, const std::string& block) {
  std::vector<std::string> blocks;
  bool header = false;
  for (const auto& [key, d] : described.items()) {
    if (!d.contains("default")) {
      blocks.push_back(key);
      continue;
    }
    if (!header) {
      if (!block.empty()) std::cout << "`" << block << "` block:\n\n";
      std::cout << "| key | default | unit | allowed | meaning |\n|---|---|---|---|---|\n";
      header = true;
    }
    std::cout << "| `" << key << "` | `" << d.at("default").dump() << "` | " << (d.contains("unit") ? cell(d.at("unit")) : "")
              << " | " << (d.contains("allowed") ? cell(d.at("allowed")) : "") << (d.contains("required") ? " (required)" : "")
              << " | " << cell(d.at("about")) << " |\n";
  }
  if (header) std::cout << "\n";
  for (const auto& b : blocks) print_markdown(described.at(b), block.empty() ? b : block + "." + b);
}

const sot::cli::Command kConfigDefaults{
    "config-defaults", "Print a component's default parameters as JSON (or --describe them with units and bounds)", [](CLI::App& sub) {
      auto args = std::make_shared<ConfigArgs>();
      std::string names;
      for (const auto& c : components()) names += std::string(names.empty() ? "" : ", ") + c.name + " (" + c.what + ")";
      sub.add_option("component", args->component, "one of: " + names)->required();
      sub.add_flag("--describe", args->describe, "print each parameter's default, type, unit, allowed values and meaning");
      sub.add_flag("--markdown", args->markdown, "with --describe: Markdown tables (as in the READMEs) instead of JSON");
      sub.callback([args] {
        for (const auto& c : components()) {
          if (args->component != c.name) continue;
          if (args->describe && args->markdown) print_markdown(c.describe(), "");
          else if (args->describe) std::cout << c.describe().dump(1) << "\n";
          else std::cout << c.defaults().dump(1) << "\n";
          return;
        }
        std::string known;
        for (const auto& c : components()) known += std::string(known.empty() ? "" : ", ") + c.name;
        throw sot::InputError("", "component", "unknown component '" + args->component + "' (known: " + known + ")");
      });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_config() { return kConfigDefaults; }
