// resolve_links: every token link of the tables -> the index of the record it names.
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <string>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "datasets/nuscenes/tables_io.hpp"
#include "datasets/nuscenes/tables_parse.hpp"
#include "datasets/nuscenes/tables_token_index.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::nuscenes {
namespace {

using detail::TokenIndex;

using detail::table_file;

/// One link field of a source table: token member -> index member in the target table.
template <class Src, class Dst>
struct Link {
  const char* field;
  Token Src::*token;
  Index Src::*index;
  const TokenIndex<Dst>* target;
  bool may_be_empty;
  int hint;  ///< index offset tried first (0: same index, -1/+1: neighbours), or kNoHint
};
constexpr int kNoHint = 1 << 30;

constexpr Index kDangling = -2;
constexpr Index kEmpty = -3;

// Resolves one link field for records [begin, end) in batches: hash and prefetch every slot,
// then every candidate record, then compare, so the cache misses of a batch overlap.
template <class Src, class Dst>
bool resolve_range(std::vector<Src>& records, std::size_t begin, std::size_t end, const Link<Src, Dst>& link) {
  constexpr std::size_t kBatch = 16;
  std::uint64_t hashes[kBatch];
  std::uint32_t pending[kBatch];
  bool bad = false;
  const TokenIndex<Dst>& target = *link.target;
  for (std::size_t b = begin; b < end; b += kBatch) {
    const std::size_t e = std::min(end, b + kBatch);
    std::size_t n = 0;
    for (std::size_t i = b; i < e; ++i) {
      Src& r = records[i];
      const Token& t = r.*link.token;
      if (t.is_null()) {
        r.*link.index = link.may_be_empty ? kNone : kEmpty;
        bad |= !link.may_be_empty;
        continue;
      }
      if (link.hint != kNoHint) {
        const Index hint = static_cast<Index>(i) + link.hint;
        if (target.is_at(t, hint)) {
          r.*link.index = hint;
          continue;
        }
      }
      hashes[n] = detail::token_hash(t);
      target.prefetch_slot(hashes[n]);
      pending[n++] = static_cast<std::uint32_t>(i - b);
    }
    for (std::size_t k = 0; k < n; ++k) target.prefetch_record(hashes[k]);
    for (std::size_t k = 0; k < n; ++k) {
      Src& r = records[b + pending[k]];
      const Index found = target.find_hashed(r.*link.token, hashes[k]);
      r.*link.index = found == kNone ? kDangling : found;
      bad |= found == kNone;
    }
  }
  return bad;
}

template <class Src, class... Dst>
void resolve_table(std::vector<Src>& records, const std::string& table_dir, const Link<Src, Dst>&... links) {
  std::atomic<bool> failed{false};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, records.size(), 4096), [&](const auto& range) {
    bool bad = false;
    ((bad |= resolve_range(records, range.begin(), range.end(), links)), ...);
    if (bad) failed.store(true, std::memory_order_relaxed);
  });
  if (!failed.load()) return;
  // Name the first bad link in file order (independent of how the work was split).
  const std::string file = table_file<Src>(table_dir);
  for (std::size_t i = 0; i < records.size(); ++i) {
    const Src& r = records[i];
    const auto check = [&](const auto& link) {
      const Index v = r.*link.index;
      if (v >= kNone) return;
      const std::string where = "token " + r.token.str() + ": field \"" + link.field + "\"";
      using Target = typename std::remove_pointer_t<decltype(link.target)>::RecordType;
      const std::string target = detail::table_name<Target>();
      if (v == kEmpty) throw InputError(file, where, "empty link to " + target);
      throw InputError(file, where, "dangling link to " + target + " \"" + (r.*link.token).str() + "\"");
    };
    (check(links), ...);
  }
}

template <class Record>
void check_tokens(const std::vector<Record>& records, const TokenIndex<Record>& index, const std::string& table_dir) {
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (records[i].token.is_null()) {
      throw InputError(table_file<Record>(table_dir), "record " + std::to_string(i) + ": field \"token\"",
                       "empty token");
    }
  }
  if (const auto& dup = index.duplicate()) {
    throw InputError(table_file<Record>(table_dir),
                     "token " + records[static_cast<std::size_t>(dup->second)].token.str() + ": field \"token\"",
                     "duplicate token (records " + std::to_string(dup->first) + " and " +
                         std::to_string(dup->second) + ")");
  }
}

void check_visibility(const Tables& t, const std::string& table_dir) {
  const std::string file = table_file<Visibility>(table_dir);
  for (std::size_t i = 0; i < t.visibility.size(); ++i) {
    if (t.visibility[i].token.empty()) {
      throw InputError(file, "record " + std::to_string(i) + ": field \"token\"", "empty token");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (t.visibility[j].token == t.visibility[i].token) {
        throw InputError(file, "token " + t.visibility[i].token + ": field \"token\"",
                         "duplicate token (records " + std::to_string(j) + " and " + std::to_string(i) + ")");
      }
    }
  }
}

// attribute_tokens and visibility_token have no index fields. They are always checked: a missing
// (optional) table or an empty one ([]) holds no record, so an annotation may then name none.
void check_annotation_extras(const Tables& t, const TokenIndex<Attribute>& attributes, const std::string& table_dir) {
  constexpr bool have_attributes = true, have_visibility = true;
  std::atomic<bool> failed{false};
  const auto bad_record = [&](const SampleAnnotation& a) {
    if (have_attributes) {
      for (const Token& at : a.attribute_tokens) {
        if (at.is_null() || attributes.find(at) == kNone) return true;
      }
    }
    if (have_visibility && !a.visibility_token.empty()) {
      bool found = false;
      for (const Visibility& v : t.visibility) found |= v.token == a.visibility_token;
      if (!found) return true;
    }
    return false;
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, t.sample_annotation.size(), 4096), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (bad_record(t.sample_annotation[i])) failed.store(true, std::memory_order_relaxed);
    }
  });
  if (!failed.load()) return;
  const std::string file = table_file<SampleAnnotation>(table_dir);
  for (const SampleAnnotation& a : t.sample_annotation) {
    if (!bad_record(a)) continue;
    const std::string where = "token " + a.token.str();
    if (have_attributes) {
      for (const Token& at : a.attribute_tokens) {
        if (at.is_null()) throw InputError(file, where + ": field \"attribute_tokens\"", "empty link to attribute");
        if (attributes.find(at) == kNone) {
          throw InputError(file, where + ": field \"attribute_tokens\"",
                           "dangling link to attribute \"" + at.str() + "\"" +
                               (t.attribute.empty() ? " (attribute.json is missing or empty)" : ""));
        }
      }
    }
    throw InputError(file, where + ": field \"visibility_token\"",
                     "dangling link to visibility " + quote_for_error(a.visibility_token) +
                         (t.visibility.empty() ? " (visibility.json is missing or empty)" : ""));
  }
}

}  // namespace

void resolve_links(Tables& t, const std::string& table_dir) {
  // Indices of every table, built in parallel; duplicates reported in a fixed table order.
  std::optional<TokenIndex<Log>> log;
  std::optional<TokenIndex<Scene>> scene;
  std::optional<TokenIndex<Sample>> sample;
  std::optional<TokenIndex<Sensor>> sensor;
  std::optional<TokenIndex<CalibratedSensor>> calibrated_sensor;
  std::optional<TokenIndex<EgoPose>> ego_pose;
  std::optional<TokenIndex<SampleData>> sample_data;
  std::optional<TokenIndex<Category>> category;
  std::optional<TokenIndex<Attribute>> attribute;
  std::optional<TokenIndex<Instance>> instance;
  std::optional<TokenIndex<SampleAnnotation>> sample_annotation;
  tbb::parallel_invoke(
      [&] { sample_data.emplace(t.sample_data); },  //
      [&] { ego_pose.emplace(t.ego_pose); },        //
      [&] { sample_annotation.emplace(t.sample_annotation); },
      [&] {
        log.emplace(t.log);
        scene.emplace(t.scene);
        sample.emplace(t.sample);
        sensor.emplace(t.sensor);
        calibrated_sensor.emplace(t.calibrated_sensor);
        category.emplace(t.category);
        attribute.emplace(t.attribute);
        instance.emplace(t.instance);
      });
  check_tokens(t.log, *log, table_dir);
  check_tokens(t.scene, *scene, table_dir);
  check_tokens(t.sample, *sample, table_dir);
  check_tokens(t.sensor, *sensor, table_dir);
  check_tokens(t.calibrated_sensor, *calibrated_sensor, table_dir);
  check_tokens(t.ego_pose, *ego_pose, table_dir);
  check_tokens(t.sample_data, *sample_data, table_dir);
  check_tokens(t.category, *category, table_dir);
  check_tokens(t.attribute, *attribute, table_dir);
  check_visibility(t, table_dir);
  check_tokens(t.instance, *instance, table_dir);
  check_tokens(t.sample_annotation, *sample_annotation, table_dir);

  const std::string& d = table_dir;
  resolve_table(t.scene, d, Link<Scene, Log>{"log_token", &Scene::log_token, &Scene::log_index, &*log, false, kNoHint},
                Link<Scene, Sample>{"first_sample_token", &Scene::first_sample_token, &Scene::first_sample_index,
                                    &*sample, false, kNoHint},
                Link<Scene, Sample>{"last_sample_token", &Scene::last_sample_token, &Scene::last_sample_index,
                                    &*sample, false, kNoHint});
  resolve_table(t.sample, d,
                Link<Sample, Scene>{"scene_token", &Sample::scene_token, &Sample::scene_index, &*scene, false, kNoHint},
                Link<Sample, Sample>{"prev", &Sample::prev, &Sample::prev_index, &*sample, true, -1},
                Link<Sample, Sample>{"next", &Sample::next, &Sample::next_index, &*sample, true, +1});
  resolve_table(t.calibrated_sensor, d,
                Link<CalibratedSensor, Sensor>{"sensor_token", &CalibratedSensor::sensor_token,
                                               &CalibratedSensor::sensor_index, &*sensor, false, kNoHint});
  resolve_table(t.sample_data, d,
                Link<SampleData, Sample>{"sample_token", &SampleData::sample_token, &SampleData::sample_index,
                                         &*sample, false, kNoHint},
                Link<SampleData, EgoPose>{"ego_pose_token", &SampleData::ego_pose_token, &SampleData::ego_pose_index,
                                          &*ego_pose, false, 0},
                Link<SampleData, CalibratedSensor>{"calibrated_sensor_token", &SampleData::calibrated_sensor_token,
                                                   &SampleData::calibrated_sensor_index, &*calibrated_sensor, false,
                                                   kNoHint},
                Link<SampleData, SampleData>{"prev", &SampleData::prev, &SampleData::prev_index, &*sample_data, true, -1},
                Link<SampleData, SampleData>{"next", &SampleData::next, &SampleData::next_index, &*sample_data, true, +1});
  resolve_table(t.instance, d,
                Link<Instance, Category>{"category_token", &Instance::category_token, &Instance::category_index,
                                         &*category, false, kNoHint},
                Link<Instance, SampleAnnotation>{"first_annotation_token", &Instance::first_annotation_token,
                                                 &Instance::first_annotation_index, &*sample_annotation, false, kNoHint},
                Link<Instance, SampleAnnotation>{"last_annotation_token", &Instance::last_annotation_token,
                                                 &Instance::last_annotation_index, &*sample_annotation, false, kNoHint});
  resolve_table(t.sample_annotation, d,
                Link<SampleAnnotation, Sample>{"sample_token", &SampleAnnotation::sample_token,
                                               &SampleAnnotation::sample_index, &*sample, false, kNoHint},
                Link<SampleAnnotation, Instance>{"instance_token", &SampleAnnotation::instance_token,
                                                 &SampleAnnotation::instance_index, &*instance, false, kNoHint},
                Link<SampleAnnotation, SampleAnnotation>{"prev", &SampleAnnotation::prev, &SampleAnnotation::prev_index,
                                                         &*sample_annotation, true, -1},
                Link<SampleAnnotation, SampleAnnotation>{"next", &SampleAnnotation::next, &SampleAnnotation::next_index,
                                                         &*sample_annotation, true, +1});
  check_annotation_extras(t, *attribute, table_dir);
}

}  // namespace sot::nuscenes
