#pragma once
// Trackers by name, each with a parameter struct read by the one parameter reader
// (src/core/params.hpp): defaults from the struct's initialisers, unknown keys rejected by name.
// Registration is explicit: register_builtin_trackers() (builtin.cpp) adds every tracker shipped
// here; a static self-registering object in a static library would be dropped by the linker.
//
// Adding a tracker: a folder src/trackers/<name>/ with the class and its parameter struct, its
// sources in src/trackers/CMakeLists.txt, and one line in builtin.cpp:
//     registry.add<MyTracker>("my-tracker", "what it does", my_params_schema());
// where MyTracker has a constructor MyTracker(const MyParams&).
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/core/params.hpp"
#include "src/trackers/tracker.hpp"

namespace sot::trackers {

struct TrackerSpec {
  std::string name;     ///< registry name, e.g. "p2p-style"
  std::string summary;  ///< one line for `sotbench trackers`
  bool uses_points = true;  ///< false: the runner need not read the scans (kalman)
  /// false: the track cache (src/runner/track_cache.hpp) never stores or reads this tracker's
  /// records, because its output can change while its parameters and files stay the same
  /// (external: the client program).
  bool cacheable = true;
  /// Keys of the normalised parameters whose string value names a file the results depend on
  /// (learned: `weights`; replay: `predictions`); the track cache hashes the files' bytes into its
  /// key and run.json records their hashes (src/runner/run_folder.hpp). An empty value names no file.
  std::vector<std::string> file_params;
  /// Keys of the normalised parameters whose string value names a file the tracker writes
  /// (external: `stderr_log`): `sotbench run` refuses one inside the dataset or over a file the run
  /// reads, as it does its own outputs (src/app/options.hpp).
  std::vector<std::string> output_params;
  /// Every parameter with its default, type, unit, bounds and description.
  std::function<nlohmann::ordered_json()> describe;
  /// The parameters read from `j` (a JSON object; keys not given keep their defaults) and written
  /// back in full: what the run records. Throws InputError naming `file` and the key.
  std::function<nlohmann::json(const nlohmann::json& j, const std::string& file)> normalise;
  /// A new tracker with the parameters of `j` (already normalised or not).
  std::function<std::unique_ptr<Tracker>(const nlohmann::json& j, const std::string& file)> make;

  /// (key, path) for every key of file_params, in order; the path is "" when `params` gives no
  /// string there (no file).
  std::vector<std::pair<std::string, std::string>> named_files(const nlohmann::json& params) const;
  /// The same for output_params.
  std::vector<std::pair<std::string, std::string>> named_outputs(const nlohmann::json& params) const;
};

class Registry {
 public:
  /// Adds a tracker whose class T is constructible from its parameter struct P; returns its spec
  /// (valid until the next add) for `cacheable` and `file_params`.
  /// Throws std::logic_error on a duplicate name.
  template <class T, class P>
  TrackerSpec& add(std::string name, std::string summary, const params::Schema<P>& schema, bool uses_points = true) {
    TrackerSpec s;
    s.name = std::move(name);
    s.summary = std::move(summary);
    s.uses_points = uses_points;
    s.describe = [schema] { return schema.describe(P{}); };
    s.normalise = [schema](const nlohmann::json& j, const std::string& file) { return schema.to_json(schema.read(j, file)); };
    s.make = [schema](const nlohmann::json& j, const std::string& file) -> std::unique_ptr<Tracker> {
      return std::make_unique<T>(schema.read(j, file));
    };
    return add(std::move(s));
  }
  TrackerSpec& add(TrackerSpec spec);
  /// Removes the tracker `name` (false when unknown). For trackers registered for one run only
  /// (the Python module's in-process trackers, src/python); never while a run uses the registry.
  bool remove(const std::string& name);

  /// nullptr when unknown.
  const TrackerSpec* find(const std::string& name) const;
  /// Throws InputError naming `file`/`where` and the known names (with the nearest as a suggestion).
  const TrackerSpec& at(const std::string& name, const std::string& file = "", const std::string& where = "tracker") const;
  const std::vector<TrackerSpec>& specs() const { return specs_; }  ///< in registration order

 private:
  std::vector<TrackerSpec> specs_;
};

/// The process-wide registry (function-local static).
Registry& registry();
/// Adds every tracker shipped with sotbench to registry() (idempotent).
void register_builtin_trackers();
/// "" when the learned trackers (p2p-lite, m2track-lite) are registered, else why not (a build
/// without libtorch): for `sotbench trackers` and `sotbench info`.
std::string learned_trackers_status();

}  // namespace sot::trackers
