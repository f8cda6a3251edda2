#include "src/trackers/replay/replay_tracker.hpp"

#include <filesystem>
#include <mutex>
#include <tuple>
#include <vector>

#include "src/contracts/records.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::trackers {
namespace {

std::string run_list(const contracts::TrackRecordSet& set) {
  std::string s;
  for (const contracts::RunKey& r : set.runs) s += (s.empty() ? "" : ", ") + quote_for_error(r.label());
  return s;
}

/// The index of the run `params` picks: an exact (tracker, variant) match when a tracker is
/// given, else the only run matching the non-empty fields.
int pick_run(const contracts::TrackRecordSet& set, const ReplayParams& p) {
  std::vector<int> exact, loose;
  for (int i = 0; i < static_cast<int>(set.runs.size()); ++i) {
    const contracts::RunKey& r = set.runs[static_cast<std::size_t>(i)];
    if (!p.tracker.empty() && r.tracker == p.tracker && r.variant == p.variant) exact.push_back(i);
    if ((p.tracker.empty() || r.tracker == p.tracker) && (p.variant.empty() || r.variant == p.variant)) loose.push_back(i);
  }
  if (exact.size() == 1) return exact[0];
  const std::string wanted = p.tracker.empty() && p.variant.empty()
                                 ? std::string("the file's only run")
                                 : "tracker " + quote_for_error(p.tracker) + " variant " + quote_for_error(p.variant);
  if (loose.empty()) throw InputError(set.file, "", "no run matches " + wanted + "; the file has: " + run_list(set));
  if (loose.size() > 1)
    throw InputError(set.file, "", "several runs match " + wanted + " (set \"tracker\" and \"variant\"); the file has: " + run_list(set));
  return loose[0];
}

std::shared_ptr<const ReplayIndex> build_index(const ReplayParams& p) {
  const std::string stem = std::filesystem::path(p.predictions).stem().string();
  const contracts::TrackRecordSet set = contracts::read_records(p.predictions, stem);
  const int run = pick_run(set, p);
  auto index = std::make_shared<ReplayIndex>();
  index->file = p.predictions;
  index->run = set.runs[static_cast<std::size_t>(run)].label();
  std::map<std::pair<Token, Token>, int> line_of;
  for (const contracts::TrackRecord& r : set.records) {
    if (r.run != run) continue;
    const auto key = std::make_pair(r.tracklet, r.sample);
    const auto [it, added] = line_of.emplace(key, r.line);
    if (!added)
      throw InputError(p.predictions, "line " + std::to_string(r.line),
                       "a second record of run " + quote_for_error(index->run) + " for tracklet " + r.tracklet.str() + " sample " +
                           r.sample.str() + " (the first is on line " + std::to_string(it->second) + ")");
    index->boxes.emplace(key, r.box);
  }
  return index;
}

}  // namespace

const params::Schema<ReplayParams>& replay_params_schema() {
  using P = ReplayParams;
  static const params::Schema<P> schema = [] {
    params::Schema<P> s;
    s.required("predictions", &P::predictions, "", "records file to play back (.csv: CSV, else JSON lines)", params::Check::non_empty())
        .field("tracker", &P::tracker, "", "run to play: its tracker name (\"\" = the file's only run)")
        .field("variant", &P::variant, "", "run to play: its variant (\"\" = any, or the run without one)");
    return s;
  }();
  return schema;
}

std::shared_ptr<const ReplayIndex> load_replay_index(const ReplayParams& params) {
  // Keyed by the file's identity as well as its name, so a rewritten file is read again.
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto size = fs::is_regular_file(params.predictions, ec) ? fs::file_size(params.predictions, ec) : 0;
  const auto time = fs::last_write_time(params.predictions, ec).time_since_epoch().count();
  using Key = std::tuple<std::string, std::uintmax_t, long long, std::string, std::string>;
  const Key key{fs::absolute(params.predictions, ec).string(), size, static_cast<long long>(time), params.tracker, params.variant};
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const ReplayIndex>> cache;
  const std::lock_guard lock(mutex);
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  auto index = build_index(params);  // InputError: nothing cached
  cache.emplace(key, index);
  return index;
}

ReplayTracker::ReplayTracker(const ReplayParams& params) : index_(load_replay_index(params)) {}

void ReplayTracker::init(const contracts::Frame&, const contracts::FirstBox& first) {
  tracklet_ = first.tracklet;
  initialised_ = true;
}

TrackOutput ReplayTracker::track(const contracts::Frame& frame, const Box& reference) {
  if (!initialised_) throw TrackerError("replay: track() before init()");
  const auto it = index_->boxes.find({tracklet_, frame.sample_token});
  if (it == index_->boxes.end())
    throw TrackerError("replay: " + index_->file + " has no record of run " + quote_for_error(index_->run) + " for tracklet " +
                       tracklet_.str() + " sample " + frame.sample_token.str());
  TrackOutput out;
  out.box = it->second;
  out.box.wlh = reference.wlh;  // the first box's size (the runner keeps it anyway)
  return out;
}

}  // namespace sot::trackers
