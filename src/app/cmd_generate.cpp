// `sotbench generate --preset P --out D [--seed S]`: a physically plausible dataset in the nuScenes
// devkit format (datasets/synth/README.md), with its realism figures and protocol fingerprint.
#include <iostream>

#include "datasets/synth/config.hpp"
#include "datasets/synth/generator.hpp"
#include "eval/difficulty.hpp"
#include "src/app/command.hpp"

namespace {

struct GenerateArgs {
  std::string preset = "mini", preset_file, out;
  std::uint64_t seed = 0;
  int threads = 0;
  bool no_images = false, print_config = false;
};

const sot::app::RegisterCommand kGenerate(
    "generate", "Generate a synthetic nuScenes-format dataset (tables, LiDAR scans, camera images, masks)", [](CLI::App& sub) {
      auto args = std::make_shared<GenerateArgs>();
      std::string presets;
      for (const auto& n : sot::synth::builtin_preset_names()) presets += (presets.empty() ? "" : ", ") + n;
      sub.add_option("--preset", args->preset, "built-in preset: " + presets)->capture_default_str();
      sub.add_option("--preset-file", args->preset_file, "preset JSON file (instead of a built-in preset)");
      sub.add_option("--out", args->out, "output folder (the dataroot)")->required();
      sub.add_option("--seed", args->seed, "random seed")->capture_default_str();
      sub.add_option("--threads", args->threads, "scenes generated in parallel (0 = all cores)")->capture_default_str();
      sub.add_flag("--no-images", args->no_images, "do not write camera JPEGs (masks and tables are still written)");
      sub.add_flag("--print-config", args->print_config, "print the effective preset as JSON before generating");
      sub.callback([args] {
        const sot::synth::GeneratorConfig config =
            args->preset_file.empty() ? sot::synth::builtin_preset(args->preset) : sot::synth::load_preset_file(args->preset_file);
        if (args->print_config) std::cout << sot::synth::to_json(config).dump(1) << "\n";
        sot::synth::GenerationOptions options;
        options.dataroot = args->out;
        options.seed = args->seed;
        options.threads = args->threads;
        if (args->no_images) options.images = false;
        options.extra_report = [threads = args->threads](const sot::nuscenes::TrackletSet& set) {
          const auto d = sot::eval::measure_difficulty(set, threads);  // the two trivial floors and the motion (eval/difficulty.hpp)
          return sot::synth::ReportSection{"difficulty_val", d.to_json(), "difficulty (val split; eval/difficulty.hpp):\n" + d.to_text()};
        };
        const auto result = sot::synth::generate_dataset(config, options);
        std::cout << result.to_text();
        std::cout << "report: " << args->out << "/generation_report.json\n";
      });
    });

}  // namespace
