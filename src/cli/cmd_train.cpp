// `sotbench train --config F [--resume]`: trains p2p-lite or m2track-lite (src/trackers/learned; the training: src/training).
#include <cstdio>
#include <iostream>
#include <memory>

#include "src/cli/command.hpp"
#include "src/app/options.hpp"
#include "src/app/progress_line.hpp"
#include "src/core/error.hpp"
#include "src/core/params.hpp"
#include "src/trackers/registry.hpp"
#if SOTBENCH_HAVE_TORCH
#include "src/training/train.hpp"
#endif

namespace {

struct TrainCommandOptions {
  std::string config;
  bool resume = false;
  bool print_config = false;
};

void run(const TrainCommandOptions& o) {
#if SOTBENCH_HAVE_TORCH
  namespace training = sot::training;
  const training::TrainConfig config = training::read_train_config(sot::params::load(o.config), o.config);
  if (o.print_config) {
    std::cout << training::train_config_schema().to_json(config).dump(2) << "\n";
    return;
  }
  sot::app::check_output_path(o.config + ": out", config.out, {{"the dataset", config.data.dataroot}, {"--config", o.config}});
  training::TrainOptions options;
  options.resume = o.resume;
  sot::app::ProgressLine loading, training_steps;  // one line per phase
  options.progress = [&](const training::TrainProgress& p) {
    (p.phase == "loading" ? loading : training_steps).update(p.done == p.total, [&] {
      char text[200];
      if (p.phase == "loading")
        std::snprintf(text, sizeof text, "train: loading %ld / %ld keyframes", p.done, p.total);
      else
        std::snprintf(text, sizeof text, "train: step %ld / %ld, epoch %d, loss %.5f, %.0f pairs/s", p.done, p.total, p.epoch + 1,
                      p.loss, p.pairs_per_second);
      return std::string(text);
    });
  };
  const training::TrainResult r = training::train(config, o.config, options);
  if (r.start_step >= r.steps) {
    std::cout << "the training in " << config.out << " is already complete (" << r.steps << " steps); weights rewritten to " << r.weights << "\n";
    return;
  }
  std::cout << "trained " << config.model << " on " << r.pairs << " pairs: steps " << r.start_step + 1 << ".." << r.steps
            << (r.start_step > 0 ? " (resumed)" : "") << ", loading " << r.seconds_loading << " s, training " << r.seconds_training
            << " s wall (" << r.cpu_seconds_training << " s CPU), " << r.pairs_per_second << " pairs/s\n";
  if (!r.losses.empty()) std::cout << "loss: first step " << r.losses.front() << ", last step " << r.losses.back() << "\n";
  std::cout << "wrote " << r.weights << " (and checkpoint.pt, loss.csv, loss.png, config.json in " << config.out << ")\n";
#else
  (void)o;
  throw sot::InputError("", "train", sot::trackers::learned_trackers_status());
#endif
}

const sot::cli::Command kTrain{
    "train", "Train a learned tracker (p2p-lite, m2track-lite) on a generated or real dataset's split", [](CLI::App& sub) {
      auto o = std::make_shared<TrainCommandOptions>();
      sub.add_option("--config", o->config, "training config (JSON; src/training/README.md)")->required();
      sub.add_flag("--resume", o->resume, "continue the training in the config's out folder from its checkpoint.pt");
      sub.add_flag("--print-config", o->print_config, "print the effective config (every key with its value) and exit");
      sub.callback([o] { run(*o); });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_train() { return kTrain; }
