// `sotbench tracklets`: builds the protocol's tracklets and prints the protocol fingerprint.
#include <iostream>
#include <memory>

#include "src/contracts/dataset.hpp"
#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/app/options.hpp"
#include "src/app/dataset_options.hpp"
#include "src/core/atomic_file.hpp"

namespace {

struct TrackletsOptions {
  sot::app::DatasetOptions data;
  std::string json_out;
};

void run(const TrackletsOptions& o) {
  if (!o.json_out.empty()) sot::app::check_output_file("--json", o.json_out, {{"the dataset", o.data.dataroot}}, {sot::app::OutputKind::json, "rule"});
  const auto loaded = sot::app::load_tracklets(o.data);
  const auto& set = loaded.set;
  std::cout << set.fingerprint.to_text();
  if (!o.json_out.empty()) {
    sot::write_file_atomically(o.json_out, sot::app::fingerprint_json(set.fingerprint).dump(2) + "\n");
    std::cout << "wrote " << o.json_out << "\n";
  }
}

const sot::cli::Command kTracklets{
    "tracklets", "Build the SOT tracklets of a split and print the protocol fingerprint", [](CLI::App& sub) {
      auto o = std::make_shared<TrackletsOptions>();
      o->data.categories = {"all"};
      sot::cli::add_dataset_options(sub, o->data);
      sub.add_option("--json", o->json_out, "also write the fingerprint as JSON to this file");
      sub.callback([o] { run(*o); });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_tracklets() { return kTracklets; }
