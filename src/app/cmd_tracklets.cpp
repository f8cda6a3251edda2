// `sotbench tracklets`: builds the protocol's tracklets and prints the protocol fingerprint.
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "datasets/nuscenes/tracklets.hpp"
#include "src/app/command.hpp"
#include "src/core/atomic_file.hpp"

namespace {

struct TrackletsOptions {
  std::string dataroot, version = "v1.0-mini", split = "val", json_out;
  std::vector<std::string> scenes, categories;
  int threads = 0;
};

nlohmann::json fingerprint_json(const sot::nuscenes::ProtocolFingerprint& fp) {
  nlohmann::json j;
  j["dataset_version"] = fp.version;
  j["split"] = fp.split;
  j["rule"] = fp.rule;
  j["categories"] = nlohmann::json::array();
  for (const auto& name : fp.category_order) {
    const auto& c = fp.per_category.at(name);
    j["categories"].push_back({{"category", name}, {"tracklets", c.tracklets}, {"frames", c.frames}});
  }
  j["total"] = {{"tracklets", fp.total_tracklets()}, {"frames", fp.total_frames()}};
  return j;
}

void run(const TrackletsOptions& o) {
  sot::nuscenes::LoadOptions load;
  load.threads = o.threads;
  const auto dataset = sot::nuscenes::Dataset::open(o.dataroot, o.version, load);
  sot::nuscenes::SceneSelection sel;
  sel.split = o.scenes.empty() ? o.split : "custom";
  sel.scene_names = o.scenes;
  const auto set = sot::nuscenes::build_tracklets(dataset, sel, o.categories);
  std::cout << set.fingerprint.to_text();
  if (!o.json_out.empty()) {
    sot::write_file_atomically(o.json_out, fingerprint_json(set.fingerprint).dump(2) + "\n");
    std::cout << "wrote " << o.json_out << "\n";
  }
}

const sot::app::RegisterCommand kTracklets(
    "tracklets", "Build the SOT tracklets of a split and print the protocol fingerprint", [](CLI::App& sub) {
      auto o = std::make_shared<TrackletsOptions>();
      sub.add_option("--dataroot", o->dataroot, "nuScenes dataroot (folder holding the version folder)")->required();
      sub.add_option("--version", o->version, "version folder, e.g. v1.0-mini, v1.0-trainval, v1.0-synth-mini")
          ->capture_default_str();
      sub.add_option("--split", o->split, "official split (val, train_track, mini_val, ...) or 'all'")->capture_default_str();
      sub.add_option("--scenes", o->scenes, "explicit scene names (overrides --split)");
      sub.add_option("--categories", o->categories, "tracking categories (default: all seven)");
      sub.add_option("--json", o->json_out, "also write the fingerprint as JSON to this file");
      sub.add_option("--threads", o->threads, "threads for loading tables (0 = all)")->capture_default_str();
      sub.callback([o] { run(*o); });
    });

}  // namespace
