// `sotbench generate --preset P --out D [--seed S] [--replace]`: a physically plausible dataset in the nuScenes
// devkit format (datasets/synth/README.md), with its realism figures and protocol fingerprint.
#include <iostream>

#include "datasets/synth/config.hpp"
#include "datasets/synth/generator.hpp"
#include "eval/difficulty.hpp"
#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/app/fidelity.hpp"
#include "src/app/options.hpp"
#include "src/core/staged_folder.hpp"

namespace {

struct GenerateArgs {
  std::string preset = "mini", preset_file, out;
  std::uint64_t seed = 0;
  int threads = 0;
  bool no_images = false, print_config = false, replace = false;
};

const sot::cli::Command kGenerate{
    "generate", "Generate a synthetic nuScenes-format dataset (tables, LiDAR scans, camera images, masks)", [](CLI::App& sub) {
      auto args = std::make_shared<GenerateArgs>();
      std::string presets;
      for (const auto& n : sot::synth::builtin_preset_names()) presets += (presets.empty() ? "" : ", ") + n;
      sub.add_option("--preset", args->preset, "built-in preset: " + presets)->capture_default_str();
      sub.add_option("--preset-file", args->preset_file, "preset JSON file (instead of a built-in preset)");
      sub.add_option("--out", args->out, "output folder (the dataroot); must be empty or new unless --replace")->required();
      sub.add_flag("--replace", args->replace, "replace a non-empty --out folder whole (after the new dataset is complete)");
      sot::cli::add_seed_option(sub, args->seed, "random seed");
      sot::cli::add_threads_option(sub, args->threads, "scenes generated in parallel");
      sub.add_flag("--no-images", args->no_images, "do not write camera JPEGs (masks and tables are still written)");
      sub.add_flag("--print-config", args->print_config, "print the effective preset as JSON before generating");
      sub.callback([args] {
        // The output location is checked before any work; the dataset is written into a staging
        // sibling and swapped into place when complete (src/core/staged_folder.hpp).
        sot::app::check_output_path("--out", args->out);
        const sot::ReplacePolicy policy{args->replace, {}, "pass --replace to replace it whole"};
        sot::check_output_folder(args->out, policy);
        const sot::synth::GeneratorConfig config =
            args->preset_file.empty() ? sot::synth::builtin_preset(args->preset) : sot::synth::load_preset_file(args->preset_file);
        if (args->print_config) std::cout << sot::synth::to_json(config).dump(1) << "\n";
        sot::synth::GenerationOptions options;
        sot::StagedFolder staged(args->out, policy);
        options.dataroot = staged.staging();
        options.seed = args->seed;
        options.threads = args->threads;
        if (args->no_images) options.images = false;
        options.extra_report = [threads = args->threads, &config](const sot::nuscenes::Dataset& dataset, const sot::contracts::TrackletSet& set) {
          const auto d = sot::eval::measure_difficulty(set, threads);  // the two trivial floors and the motion (eval/difficulty.hpp)
          sot::app::FidelityInputs inputs;  // how close to nuScenes' published statistics (src/app/fidelity.hpp)
          inputs.split = config.output.scene_names == "train_track" ? "train_track" : "val";
          inputs.scans = !config.output.tables_only;
          inputs.masks = inputs.scans && config.output.masks;
          inputs.threads = threads;
          const auto f = sot::app::measure_fidelity(dataset, set, inputs);
          return std::vector<sot::synth::ReportSection>{
              {"difficulty_val", d.to_json(), "## Difficulty (val split; eval/difficulty.hpp)\n\n" + d.to_text()},
              {"fidelity", f.to_json(), f.to_markdown()}};
        };
        auto result = sot::synth::generate_dataset(config, options);
        staged.commit();
        result.dataroot = args->out;
        std::cout << result.to_text();
        std::cout << "report: " << args->out << "/generation_report.json\n";
      });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_generate() { return kGenerate; }
