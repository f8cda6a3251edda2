#include "src/cli/cli_options.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::cli {

using app::DatasetOptions;
using app::kMaxThreads;

CLI::Option* add_threads_option(CLI::App& sub, int& threads, const std::string& help) {
  return sub.add_option("--threads", threads, help + " (0 = all cores, at most " + std::to_string(kMaxThreads) + ")")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxThreads));
}

CLI::Option* add_seed_option(CLI::App& sub, std::uint64_t& seed, const std::string& help) {
  auto* option = sub.add_option_function<std::string>(
      "--seed",
      [&seed](const std::string& text) {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ec != std::errc() || ptr != end) {
          throw CLI::ValidationError("--seed", quote_for_error(text) + " is not an integer from 0 to 18446744073709551615");
        }
        seed = value;
      },
      help + " (0 to 2^64-1)");
  option->default_str(std::to_string(seed));
  return option;
}

CLI::Option* check_finite_range(CLI::Option* option, double lo, double hi) {
  return option->check(CLI::Range(lo, hi))->check(CLI::Validator(
      [](std::string& text) {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        return end != text.c_str() && *end == 0 && std::isfinite(x) ? std::string() : std::string("not a finite number");
      },
      "FINITE"));
}

void reject_empty_values(CLI::App& sub) {
  const CLI::Validator non_empty(
      [](std::string& text) { return text.empty() ? std::string("empty value (leave the option out for its default)") : std::string(); },
      "NON-EMPTY");
  for (CLI::Option* option : sub.get_options())
    if (option->get_type_size_max() > 0) option->check(non_empty);
}

void add_dataroot_options(CLI::App& sub, DatasetOptions& o, bool dataroot_required) {
  sub.add_option("--dataroot", o.dataroot, "nuScenes dataroot (folder holding the version folder)")->required(dataroot_required);
  sub.add_option("--version", o.version, "version folder, e.g. v1.0-trainval, v1.0-mini, v1.0-synth-mini")->capture_default_str();
}

void add_dataset_override_options(CLI::App& sub, std::string& dataroot, std::string& version, const std::string& what) {
  sub.add_option("--dataroot", dataroot, "nuScenes dataroot (default: the dataroot of " + what + ")");
  sub.add_option("--version", version, "version folder (default: the version of " + what + ")");
}

void add_keyframe_options(CLI::App& sub, DatasetOptions& o, bool dataroot_required) {
  add_dataroot_options(sub, o, dataroot_required);
  sub.add_option("--split", o.split, "official split (val, train_track, mini_val, ...) or 'all'")->capture_default_str();
  sub.add_option("--scenes", o.scenes, "explicit scene names (overrides --split)");
  add_threads_option(sub, o.threads, "threads; results do not depend on it");
}

void add_dataset_options(CLI::App& sub, DatasetOptions& o) {
  add_keyframe_options(sub, o);
  sub.add_option("--categories", o.categories, "tracking categories, or 'all' for the seven")->capture_default_str();
}

void add_virtual_points_options(CLI::App& sub, VirtualPointsOptions& o) {
  sub.add_option("--virtual-points", o.source,
                 "where the cues come from: generated (from the masks), or the MVP / MVCTrack release's files: mvp "
                 "(samples/LIDAR_TOP_VIRTUAL/<scan>.pkl.npy) or mvp:DIR")
      ->capture_default_str();
  sub.add_option("--virtual-points-missing", o.missing, "with files: a keyframe without its file is an error, or has no cues (none), counted")
      ->check(CLI::IsMember({"error", "none"}))
      ->capture_default_str();
  check_finite_range(sub.add_option("--virtual-points-min-score", o.min_score,
                                    "with files: rows whose mask score is lower are dropped (0: keep all, as the release does)"),
                     0.0, 1.0)
      ->capture_default_str();
}

cues::VirtualPoints checked_virtual_points(const CLI::App& sub, const VirtualPointsOptions& o,
                                           const std::vector<std::string>& generator_options) {
  cues::VirtualPoints points = cues::VirtualPoints::parse(o.source, "--virtual-points");
  if (points.from_files()) {
    for (const std::string& name : generator_options)
      if (sub.count(name) > 0)
        throw InputError("", name, "does not apply to virtual points read from files (--virtual-points " + o.source +
                                       "): the files hold the cues as their generator made them");
    points.missing_none = o.missing == "none";
    points.min_score = o.min_score;
  } else {
    for (const char* name : {"--virtual-points-missing", "--virtual-points-min-score"})
      if (sub.count(name) > 0) throw InputError("", name, "applies to virtual points read from files only (--virtual-points mvp or mvp:DIR)");
  }
  return points;
}

}  // namespace sot::cli
