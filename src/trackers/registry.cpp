#include "src/trackers/registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::trackers {

TrackerSpec& Registry::add(TrackerSpec spec) {
  if (find(spec.name)) throw std::logic_error("tracker '" + spec.name + "' registered twice");
  return specs_.emplace_back(std::move(spec));
}

bool Registry::remove(const std::string& name) {
  const auto it = std::find_if(specs_.begin(), specs_.end(), [&](const TrackerSpec& s) { return s.name == name; });
  if (it == specs_.end()) return false;
  specs_.erase(it);
  return true;
}

namespace {

std::vector<std::pair<std::string, std::string>> strings_at(const std::vector<std::string>& keys, const nlohmann::json& params) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& key : keys) {
    const auto it = params.find(key);
    out.emplace_back(key, it != params.end() && it->is_string() ? it->get<std::string>() : "");
  }
  return out;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> TrackerSpec::named_files(const nlohmann::json& params) const {
  return strings_at(file_params, params);
}

std::vector<std::pair<std::string, std::string>> TrackerSpec::named_outputs(const nlohmann::json& params) const {
  return strings_at(output_params, params);
}

const TrackerSpec* Registry::find(const std::string& name) const {
  for (const TrackerSpec& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

const TrackerSpec& Registry::at(const std::string& name, const std::string& file, const std::string& where) const {
  if (const TrackerSpec* s = find(name)) return *s;
  std::vector<std::string> names;
  std::string list;
  for (const TrackerSpec& s : specs_) {
    names.push_back(s.name);
    list += (list.empty() ? "" : ", ") + s.name;
  }
  std::string problem = "unknown tracker " + quote_for_error(name);
  if (const std::string near = params::nearest_key(name, names); !near.empty()) problem += " (did you mean '" + near + "'?)";
  throw InputError(file, where, problem + "; known: " + list);
}

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace sot::trackers
