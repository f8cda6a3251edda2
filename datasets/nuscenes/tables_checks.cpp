// check_tables: the consistency rules the devkit's tables obey beyond valid links (PROTOCOL.md
// section 2 builds tracklets on them): counts are non-negative, prev mirrors next, every
// rotation is a unit quaternion, names are unique, filenames stay inside the dataroot, and each
// scene's sample chain and each instance's annotation chain hold exactly the records that name
// that scene / instance, once each, and agree with the counts and last tokens.
//
// Records are checked in parallel; the error reported is the first one in a fixed order (record
// checks in table order, then scene chains, then instance chains; records in file order), so it
// does not depend on the thread count.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "datasets/nuscenes/tables_io.hpp"
#include "datasets/nuscenes/tables_parse.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/transform.hpp"

namespace sot::nuscenes {
namespace {

struct Issue {
  std::string field;    ///< "" when about the record as a whole
  std::string problem;
};
using Check = std::optional<Issue>;

using detail::table_file;

/// Index of the first record for which check(i) finds an issue (parallel), or nullopt.
template <class Fn>
std::optional<std::size_t> first_issue(std::size_t n, const Fn& check) {
  constexpr std::size_t kNo = std::numeric_limits<std::size_t>::max();
  const std::size_t first = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, 2048), kNo,
      [&](const tbb::blocked_range<std::size_t>& r, std::size_t best) {
        for (std::size_t i = r.begin(); i < r.end() && i < best; ++i) {
          if (check(i)) return i;
        }
        return best;
      },
      [](std::size_t a, std::size_t b) { return std::min(a, b); });
  if (first == kNo) return std::nullopt;
  return first;
}

/// Runs check over every record of `records`; throws the first issue naming file and token.
template <class Record, class Fn>
void check_records(const std::vector<Record>& records, const std::string& table_dir, const Fn& check) {
  const auto bad = first_issue(records.size(), check);
  if (!bad) return;
  const Issue issue = *check(*bad);
  std::string where = "token " + detail::token_text(records[*bad]);
  if (!issue.field.empty()) where += ": field \"" + issue.field + "\"";
  throw InputError(table_file<Record>(table_dir), where, issue.problem);
}

Check non_negative(const char* field, int value) {
  if (value >= 0) return std::nullopt;
  return Issue{field, "negative count " + std::to_string(value)};
}

Check unit_rotation(const Quat& q) {
  try {
    quaternion_wxyz(q);
  } catch (const std::invalid_argument& e) {
    return Issue{"rotation", e.what()};
  }
  return std::nullopt;
}

/// prev / next of record i in a doubly linked table: the neighbour must point back.
template <class Record>
Check mirrored(const std::vector<Record>& r, std::size_t i) {
  const Record& x = r[i];
  if (x.next_index >= 0 && r[static_cast<std::size_t>(x.next_index)].prev_index != static_cast<Index>(i)) {
    const Record& n = r[static_cast<std::size_t>(x.next_index)];
    return Issue{"next", "names " + n.token.str() + ", whose prev is " +
                             (n.prev.is_null() ? std::string("empty") : n.prev.str()) + " instead of this record"};
  }
  if (x.prev_index >= 0 && r[static_cast<std::size_t>(x.prev_index)].next_index != static_cast<Index>(i)) {
    const Record& p = r[static_cast<std::size_t>(x.prev_index)];
    return Issue{"prev", "names " + p.token.str() + ", whose next is " +
                             (p.next.is_null() ? std::string("empty") : p.next.str()) + " instead of this record"};
  }
  return std::nullopt;
}

/// A filename relative to the dataroot that stays inside it.
Check inside_dataroot(std::string_view filename) {
  if (!filename.empty() && filename.front() == '/')
    return Issue{"filename", quote_for_error(filename) + " is absolute (it must be relative to the dataroot)"};
  std::size_t begin = 0;
  while (begin <= filename.size()) {
    const std::size_t end = std::min(filename.find('/', begin), filename.size());
    if (filename.compare(begin, end - begin, "..") == 0 && end - begin == 2)
      return Issue{"filename", quote_for_error(filename) + " climbs out of the dataroot ('..')"};
    begin = end + 1;
  }
  return std::nullopt;
}

/// The first record whose name repeats an earlier one's.
template <class Record>
void check_unique_names(const std::vector<Record>& records, const std::string& table_dir) {
  std::unordered_map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto [it, fresh] = seen.emplace(records[i].name, i);
    if (!fresh) {
      throw InputError(table_file<Record>(table_dir), "token " + records[i].token.str() + ": field \"name\"",
                       "duplicate name " + quote_for_error(records[i].name) + " (records " + std::to_string(it->second) +
                           " and " + std::to_string(i) + ")");
    }
  }
}

/// How many records of `members` name each owner (member.*owner_index).
template <class Member>
std::vector<int> owned_counts(const std::vector<Member>& members, Index Member::*owner_index, std::size_t owners) {
  std::vector<int> counts(owners, 0);
  for (const Member& m : members) {
    if (m.*owner_index >= 0) ++counts[static_cast<std::size_t>(m.*owner_index)];
  }
  return counts;
}

/// Scene s: first_sample -> next ... holds exactly the samples that name s, ends at
/// last_sample and has nbr_samples samples.
Check scene_chain(const Tables& t, std::size_t s, const std::vector<int>& owned) {
  const Scene& scene = t.scene[s];
  const auto tok = [&](Index m) { return t.sample[static_cast<std::size_t>(m)].token.str(); };
  if (t.sample[static_cast<std::size_t>(scene.first_sample_index)].prev_index != kNone)
    return Issue{"first_sample_token", "sample " + tok(scene.first_sample_index) + " has a prev, so it does not start the scene"};
  int length = 0;
  Index end = kNone;
  for (Index m = scene.first_sample_index; m != kNone; end = m, m = t.sample[static_cast<std::size_t>(m)].next_index) {
    const Index other = t.sample[static_cast<std::size_t>(m)].scene_index;
    if (other != static_cast<Index>(s)) {
      return Issue{"first_sample_token", "the sample chain runs into sample " + tok(m) + ", whose scene_token is " +
                                             t.scene[static_cast<std::size_t>(other)].token.str()};
    }
    if (++length > owned[s]) return Issue{"first_sample_token", "the sample chain loops (it passes sample " + tok(m) + " twice)"};
  }
  if (end != scene.last_sample_index)
    return Issue{"last_sample_token", "is " + scene.last_sample_token.str() + " but the chain first_sample_token -> next ends at " + tok(end)};
  if (length != owned[s]) {
    for (std::size_t m = 0; m < t.sample.size(); ++m) {
      if (t.sample[m].scene_index != static_cast<Index>(s)) continue;
      bool on_chain = false;
      for (Index c = scene.first_sample_index; c != kNone && !on_chain; c = t.sample[static_cast<std::size_t>(c)].next_index)
        on_chain = c == static_cast<Index>(m);
      if (!on_chain)
        return Issue{"first_sample_token", "sample " + t.sample[m].token.str() + " names this scene but is not on its chain"};
    }
  }
  if (length != scene.nbr_samples)
    return Issue{"nbr_samples", "is " + std::to_string(scene.nbr_samples) + " but the chain holds " + std::to_string(length) + " samples"};
  return std::nullopt;
}

/// Instance i: first_annotation -> next ... holds exactly the annotations that name i, one per
/// sample, ends at last_annotation and has nbr_annotations annotations.
Check instance_chain(const Tables& t, std::size_t i, const std::vector<int>& owned) {
  const Instance& inst = t.instance[i];
  const auto& ann = t.sample_annotation;
  const auto tok = [&](Index a) { return ann[static_cast<std::size_t>(a)].token.str(); };
  if (ann[static_cast<std::size_t>(inst.first_annotation_index)].prev_index != kNone)
    return Issue{"first_annotation_token", "annotation " + tok(inst.first_annotation_index) + " has a prev, so it does not start a chain"};
  int length = 0;
  Index end = kNone;
  std::vector<std::pair<Index, Index>> samples;  // (sample, annotation)
  for (Index a = inst.first_annotation_index; a != kNone; end = a, a = ann[static_cast<std::size_t>(a)].next_index) {
    const Index other = ann[static_cast<std::size_t>(a)].instance_index;
    if (other != static_cast<Index>(i)) {
      const std::string via = end == kNone ? std::string("first_annotation_token") : "the next of annotation " + tok(end);
      return Issue{"first_annotation_token", "the annotation chain runs into another instance: " + via + " is " + tok(a) +
                                                 ", which belongs to instance " + t.instance[static_cast<std::size_t>(other)].token.str()};
    }
    if (++length > owned[i]) return Issue{"first_annotation_token", "the annotation chain loops (it passes " + tok(a) + " twice)"};
    samples.emplace_back(ann[static_cast<std::size_t>(a)].sample_index, a);
  }
  std::sort(samples.begin(), samples.end());
  for (std::size_t k = 1; k < samples.size(); ++k) {
    if (samples[k].first == samples[k - 1].first)
      return Issue{"first_annotation_token", "two annotations of this instance on sample " +
                                                 t.sample[static_cast<std::size_t>(samples[k].first)].token.str() + " (" +
                                                 tok(samples[k - 1].second) + " and " + tok(samples[k].second) + ")"};
  }
  if (end != inst.last_annotation_index)
    return Issue{"last_annotation_token", "is " + inst.last_annotation_token.str() + " but the chain first_annotation_token -> next ends at " + tok(end)};
  if (length != owned[i]) {
    for (std::size_t a = 0; a < ann.size(); ++a) {
      if (ann[a].instance_index != static_cast<Index>(i)) continue;
      const bool on_chain = std::any_of(samples.begin(), samples.end(), [&](const auto& p) { return p.second == static_cast<Index>(a); });
      if (!on_chain) return Issue{"first_annotation_token", "annotation " + ann[a].token.str() + " names this instance but is not on its chain"};
    }
  }
  if (length != inst.nbr_annotations)
    return Issue{"nbr_annotations", "is " + std::to_string(inst.nbr_annotations) + " but the chain holds " + std::to_string(length) + " annotations"};
  return std::nullopt;
}

}  // namespace

void check_tables(const Tables& t, const std::string& table_dir) {
  // Record checks, in the order of the Tables struct.
  check_records(t.scene, table_dir, [&](std::size_t i) { return non_negative("nbr_samples", t.scene[i].nbr_samples); });
  check_unique_names(t.scene, table_dir);
  check_records(t.sample, table_dir, [&](std::size_t i) { return mirrored(t.sample, i); });
  check_records(t.calibrated_sensor, table_dir, [&](std::size_t i) { return unit_rotation(t.calibrated_sensor[i].rotation); });
  check_records(t.ego_pose, table_dir, [&](std::size_t i) { return unit_rotation(t.ego_pose[i].rotation); });
  check_records(t.sample_data, table_dir, [&](std::size_t i) -> Check {
    if (auto issue = mirrored(t.sample_data, i)) return issue;
    return inside_dataroot(t.sample_data[i].filename);
  });
  check_unique_names(t.category, table_dir);
  check_records(t.instance, table_dir, [&](std::size_t i) { return non_negative("nbr_annotations", t.instance[i].nbr_annotations); });
  check_records(t.sample_annotation, table_dir, [&](std::size_t i) -> Check {
    const SampleAnnotation& a = t.sample_annotation[i];
    if (auto issue = non_negative("num_lidar_pts", a.num_lidar_pts)) return issue;
    if (auto issue = non_negative("num_radar_pts", a.num_radar_pts)) return issue;
    if (auto issue = unit_rotation(a.rotation)) return issue;
    return mirrored(t.sample_annotation, i);
  });
  // Chains: every scene's samples, every instance's annotations.
  const std::vector<int> scene_samples = owned_counts(t.sample, &Sample::scene_index, t.scene.size());
  check_records(t.scene, table_dir, [&](std::size_t s) { return scene_chain(t, s, scene_samples); });
  const std::vector<int> instance_annotations = owned_counts(t.sample_annotation, &SampleAnnotation::instance_index, t.instance.size());
  check_records(t.instance, table_dir, [&](std::size_t i) { return instance_chain(t, i, instance_annotations); });
}

}  // namespace sot::nuscenes
