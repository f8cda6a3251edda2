#include "src/app/run_evaluation.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "src/app/progress_line.hpp"
#include "src/core/error.hpp"

namespace sot::app {

DatasetOptions dataset_options_of(const runner::ExperimentConfig& config, int threads, const std::string& file) {
  DatasetOptions o;
  o.source = file;
  o.dataroot = config.dataroot;
  o.version = config.version;
  o.split = config.split;
  o.scenes = config.scenes;
  o.categories = config.categories;
  o.threads = threads;
  return o;
}

std::vector<std::string> fingerprint_lines_of(const contracts::TrackletSet& set) {
  std::vector<std::string> lines;
  std::istringstream in(set.fingerprint.to_text());
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

runner::RunOptions::ProgressFn make_progress_printer(double period_s) {
  auto line = std::make_shared<ProgressLine>(period_s);
  return [line](const runner::Progress& p) {
    line->update(p.tracklets_done == p.tracklets_total, [&] {
      const double fps = p.seconds > 0 ? static_cast<double>(p.frames_done - p.frames_resumed) / p.seconds : 0.0;
      const double eta = fps > 0 ? static_cast<double>(p.frames_total - p.frames_done) / fps : 0.0;
      char text[200];
      std::snprintf(text, sizeof text, "run: %ld / %ld frames (%zu / %zu tracklets), %.0f frames/s, ETA %.0f s", p.frames_done,
                    p.frames_total, p.tracklets_done, p.tracklets_total, fps, eta);
      return std::string(text);
    });
  };
}

EvalSettings eval_settings_of(const runner::ExperimentConfig& config, bool paper_reference, const std::string& file) {
  contracts::ReportSettings report = config.report;
  report.paper = report.paper || paper_reference;
  return eval_settings_of(config.breakdowns, report, file, {}, true);
}

// The report's count of the frames a variant reading virtual points from files found no file for
// (virtual_points_missing none: no cues on them), per variant; the same on every thread count.
std::vector<std::string> missing_virtual_point_notes(const runner::ExperimentConfig& config, const LoadedTracklets& loaded) {
  std::vector<std::string> notes;
  for (const runner::CueVariant& v : config.variants) {
    if (!v.cues || !v.points.from_files() || !v.points.missing_none) continue;
    std::map<std::size_t, bool> missing;  // per keyframe
    long frames = 0, without = 0;
    for (const contracts::Tracklet& t : loaded.set.tracklets)
      for (const contracts::TrackletFrame& f : t.frames) {
        auto [it, fresh] = missing.try_emplace(f.keyframe, false);
        if (fresh) {
          std::error_code ec;
          it->second = !std::filesystem::exists(cues::virtual_points_file(v.points, loaded.dataset.frame(f.keyframe, false)), ec);
        }
        ++frames;
        without += it->second;
      }
    notes.push_back("variant " + v.label + ": " + std::to_string(without) + " of " + std::to_string(frames) +
                    " tracklet frames had no virtual-point file (" + v.points.name() + ", virtual_points_missing none): no cues on them");
  }
  return notes;
}

void evaluate_run_folder(const std::string& out_dir, const runner::ExperimentConfig& config, const LoadedTracklets& loaded,
                         const runner::Assembled& files, bool paper_reference, int threads, const std::string& shown_dir) {
  // Where the files are once the run folder is in place (merge writes into a staging folder).
  const std::filesystem::path shown = shown_dir.empty() ? std::filesystem::path(out_dir) : std::filesystem::path(shown_dir);
  const std::string predictions_file = (shown / "predictions.jsonl").string(), failures_file = (shown / "failures.json").string();
  EvalSettings settings = eval_settings_of(config, paper_reference, predictions_file);
  // A failed tracklet x run has no records: its frames, and only those, count as overlap 0 /
  // error infinity (a frame missing anywhere else is an error).
  for (const runner::Failure& f : files.failures) settings.config.failed.emplace(f.run, f.tracklet);
  settings.config.threads = threads;
  settings.report.inputs = {predictions_file};
  std::vector<contracts::TrackRecordSet> predictions;
  if (files.records > 0) {
    predictions.push_back(contracts::read_records(files.predictions, "run"));
    predictions.back().file = predictions_file;  // where it will be: merge reads it from its staging folder
  }
  if (predictions.empty()) throw InputError(predictions_file, "", "no records: every tracklet failed (see " + failures_file + ")");
  eval::EvalResult result = score_records(loaded.set, loaded.categories, config.dataroot, predictions, settings.config);
  if (!files.failures.empty())
    result.notes.push_back(std::to_string(files.failures.size()) + " tracklet x run(s) failed (" + failures_file +
                           "): their frames are scored as overlap 0 / error infinity");
  for (std::string& note : missing_virtual_point_notes(config, loaded)) result.notes.push_back(std::move(note));
  const auto written = write_reports_and_summary(result, (std::filesystem::path(out_dir) / "report").string(), settings.report);
  std::cout << "wrote " << predictions_file << ", " << failures_file << " and " << written.size() << " report files in "
            << (shown / "report").string() << "\n";
}

}  // namespace sot::app
