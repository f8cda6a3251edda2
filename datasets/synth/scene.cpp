#include "datasets/synth/scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/synth/annotation_model.hpp"
#include "datasets/synth/camera_view.hpp"
#include "datasets/synth/random.hpp"
#include "datasets/synth/image_writer.hpp"
#include "datasets/synth/segmentor.hpp"
#include "datasets/synth/world.hpp"
#include "src/core/box.hpp"
#include "src/masks/mask_file.hpp"
#include "src/masks/mask_source.hpp"

namespace sot::synth {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

constexpr std::int64_t kKeyframeUs = 500000;  // 2 Hz

nuscenes::Vec3 vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The visibility token of a visible fraction (nuScenes levels v0-40, v40-60, v60-80, v80-100).
std::string visibility_token(double fraction) {
  if (fraction < 0.4) return "1";
  if (fraction < 0.6) return "2";
  if (fraction < 0.8) return "3";
  return "4";
}

// Radar mounts of table-only presets (approximate positions on the ego; no radar data is written).
std::pair<nuscenes::Vec3, nuscenes::Quat> radar_mount(const std::string& channel) {
  double x = 3.41, y = 0.0, yaw = 0.0;
  if (channel == "RADAR_FRONT_LEFT") x = 2.42, y = 0.80, yaw = M_PI / 2;
  if (channel == "RADAR_FRONT_RIGHT") x = 2.42, y = -0.80, yaw = -M_PI / 2;
  if (channel == "RADAR_BACK_LEFT") x = -0.56, y = 0.63, yaw = M_PI * 0.95;
  if (channel == "RADAR_BACK_RIGHT") x = -0.56, y = -0.63, yaw = -M_PI * 0.95;
  return {{x, y, 0.5}, to_wxyz(yaw_quaternion(yaw))};
}

// The points of a scan binned on a horizontal grid, so each box tests only the points near it.
class PointGrid {
 public:
  PointGrid(const Eigen::Matrix3Xd& pts, double cell) : cell_(cell) {
    entries_.reserve(static_cast<std::size_t>(pts.cols()));
    for (Eigen::Index i = 0; i < pts.cols(); ++i)
      entries_.push_back({cell_of(pts(0, i)), cell_of(pts(1, i)), static_cast<int>(i)});
    std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
      return std::tie(a.ix, a.iy, a.index) < std::tie(b.ix, b.iy, b.index);
    });
  }
  /// Indices of every point whose cell overlaps the square of half side `reach` around c (a superset of the points within reach).
  void gather(const Eigen::Vector3d& c, double reach, std::vector<int>& out) const {
    out.clear();
    const int x0 = cell_of(c.x() - reach), x1 = cell_of(c.x() + reach), y0 = cell_of(c.y() - reach), y1 = cell_of(c.y() + reach);
    for (int ix = x0; ix <= x1; ++ix) {
      auto it = std::lower_bound(entries_.begin(), entries_.end(), Entry{ix, y0, -1}, [](const Entry& a, const Entry& b) {
        return std::tie(a.ix, a.iy, a.index) < std::tie(b.ix, b.iy, b.index);
      });
      for (; it != entries_.end() && it->ix == ix && it->iy <= y1; ++it) out.push_back(it->index);
    }
  }

 private:
  struct Entry {
    int ix, iy, index;
  };
  int cell_of(double v) const { return static_cast<int>(std::floor(v / cell_)); }
  double cell_;
  std::vector<Entry> entries_;
};

struct PendingAnnotation {
  int keyframe = 0;
  nuscenes::SampleAnnotation record;
};

// A camera's mask file, written once the scene's sample_annotation tokens are known (each mask
// names the annotation it shows).
struct PendingMasks {
  std::string path;
  masks::MaskFile file;
  std::vector<int> source_agent;  // per instance (-1: a false positive)
  int keyframe = 0;
  std::size_t set = 0;  // index in output.segmentor_sizes
};

}  // namespace

TokenSpace::TokenSpace(const std::string& preset, std::uint64_t seed)
    : prefix_("sotbench-synth/" + preset + "/" + std::to_string(seed) + "/") {}

Token TokenSpace::operator()(const std::string& table, std::uint64_t scene, std::uint64_t local) const {
  return make_token(prefix_ + table, (scene << 32) | local);
}

SceneGenerator::SceneGenerator(const GeneratorConfig& config, const GenerationOptions& options, const SharedRecords& shared)
    : config_(config),
      options_(options),
      shared_(shared),
      rig_(nuscenes_rig()),
      lidar_(config.lidar, nuscenes_rig()),
      tokens_(config.preset, options.seed) {
  images_ = options.images.value_or(config.output.images) && !config.output.tables_only;
  for (const std::string& size : config.output.segmentor_sizes) {  // checked by the preset's reader
    int width = 0, height = 0;
    masks::parse_resolution(size, width, height, "output.segmentor_sizes");
    segmentor_sizes_.emplace_back(width, height);
  }
}

SceneResult SceneGenerator::run(const SceneJob& job) const {
  SceneResult out;
  nuscenes::Tables& T = out.tables;
  const auto scene_idx = static_cast<std::uint64_t>(job.index);
  const std::uint64_t scene_seed = derive_seed(options_.seed, {scene_idx});
  const bool files = !config_.output.tables_only;
  const double duration = 0.5 * job.keyframes;

  auto t_world = Clock::now();
  const SceneWorld world = build_scene_world(config_.world, derive_seed(scene_seed, {1}), duration, config_.motion);
  out.times.world_ms += ms_since(t_world);
  const int num_objects = static_cast<int>(world.agents.size());
  const SegmentorParams& seg_params = config_.segmentor;

  // Calibrated sensors of this scene (the real rig).
  const auto& sensors = shared_.sensors.sensors;
  for (std::size_t c = 0; c < sensors.size(); ++c) {
    nuscenes::CalibratedSensor cs;
    cs.token = tokens_("calibrated_sensor", scene_idx, c);
    cs.sensor_token = sensors[c].token;
    if (c == 0) {
      cs.translation = rig_.lidar_translation;
      cs.rotation = rig_.lidar_rotation;
    } else if (c <= 6) {
      const RigCamera& cam = rig_.cameras[c - 1];
      cs.translation = cam.translation;
      cs.rotation = cam.rotation;
      cs.camera_intrinsic = cam.intrinsic;
    } else {
      cs.translation = radar_mount(sensors[c].channel).first;
      cs.rotation = radar_mount(sensors[c].channel).second;
    }
    T.calibrated_sensor.push_back(cs);
  }
  std::vector<Transform> sensor2ego(sensors.size());
  for (std::size_t c = 0; c < sensors.size(); ++c)
    sensor2ego[c] = make_transform(T.calibrated_sensor[c].translation, T.calibrated_sensor[c].rotation);

  // One sample_data (with its own ego pose at its own timestamp) of a channel.
  std::uint64_t sd_local = 0;
  std::vector<std::size_t> sd_channel;  // channel of each sample_data, for the prev/next chains
  auto add_sample_data = [&](std::size_t channel, std::int64_t ts, int sample, bool key, const std::string& filename,
                             const std::string& format, int width, int height) -> std::size_t {
    const double t = static_cast<double>(ts - job.start_us) * 1e-6;
    const Transform ego = world.ego_pose(t);
    nuscenes::EgoPose pose;
    pose.token = tokens_("ego_pose", scene_idx, sd_local);
    pose.timestamp = ts;
    pose.translation = vec3(ego.translation());
    pose.rotation = to_wxyz(Eigen::Quaterniond(ego.linear()));
    T.ego_pose.push_back(pose);
    nuscenes::SampleData sd;
    sd.token = tokens_("sample_data", scene_idx, sd_local);
    sd.sample_token = T.sample[static_cast<std::size_t>(sample)].token;
    sd.ego_pose_token = pose.token;
    sd.calibrated_sensor_token = T.calibrated_sensor[channel].token;
    sd.timestamp = ts;
    sd.filename = filename;
    sd.fileformat = format;
    sd.width = width;
    sd.height = height;
    sd.is_key_frame = key;
    sd_channel.push_back(channel);
    T.sample_data.push_back(sd);
    ++sd_local;
    return T.sample_data.size() - 1;
  };
  auto file_name = [&](const std::string& folder, std::size_t channel, std::int64_t ts, const std::string& ext) {
    return folder + "/" + sensors[channel].channel + "/" + job.logfile + "__" + sensors[channel].channel + "__" +
           std::to_string(ts) + ext;
  };
  auto record_pose = [&](std::size_t sd_index) {
    const auto& p = T.ego_pose[sd_index];
    return make_transform(p.translation, p.rotation);
  };

  // Samples.
  nuscenes::Scene scene;
  scene.token = tokens_("scene", scene_idx, 0);
  scene.name = job.name;
  scene.description = "generated (sotbench synth, preset " + config_.preset + ", seed " + std::to_string(options_.seed) + "): " +
                      std::to_string(world.roads.size()) + " roads, " + std::to_string(world.agents.size()) + " agents";
  scene.log_token = job.log_token;
  scene.nbr_samples = job.keyframes;
  for (int k = 0; k < job.keyframes; ++k) {
    nuscenes::Sample s;
    s.token = tokens_("sample", scene_idx, static_cast<std::uint64_t>(k));
    s.timestamp = job.start_us + k * kKeyframeUs;
    s.scene_token = scene.token;
    if (k > 0) {
      s.prev = T.sample.back().token;
      T.sample.back().next = s.token;
    }
    T.sample.push_back(s);
  }
  scene.first_sample_token = T.sample.front().token;
  scene.last_sample_token = T.sample.back().token;

  std::vector<std::vector<PendingAnnotation>> per_agent(world.agents.size());
  // Per-instance annotation slack (sizes constant per instance), from (scene, agent).
  std::vector<BoxSlack> slack(world.agents.size());
  for (std::size_t a = 0; a < world.agents.size(); ++a) {
    Rng rng(derive_seed(scene_seed, {5, static_cast<std::uint64_t>(a)}));
    slack[a] = draw_slack(config_.annotation, rng);
  }
  const double range = config_.world.annotation_range_m;
  const std::string pcd_ext = ".pcd.bin";

  RenderedView view;      // buffers reused by every camera of the scene
  RenderedView set_view;  // the masks-only render of a smaller segmentor size, likewise
  std::vector<PendingMasks> pending_masks;
  if (files && config_.output.masks) out.mask_sets.resize(segmentor_sizes_.size());
  for (int k = 0; k < job.keyframes; ++k) {
    const std::int64_t ts = T.sample[static_cast<std::size_t>(k)].timestamp;
    const double t = static_cast<double>(ts - job.start_us) * 1e-6;

    // LIDAR_TOP keyframe: scan, file, and the points in the global frame for the annotation counts.
    const std::string lidar_file = file_name("samples", 0, ts, pcd_ext);
    const std::size_t lidar_sd = add_sample_data(0, ts, k, true, lidar_file, "pcd", 0, 0);
    const Eigen::Vector2d ego_xy = world.ego_pose(t).translation().head<2>();
    auto t_scan = Clock::now();
    const WorldSnapshot lidar_world = world.snapshot(t, ego_xy, config_.lidar.max_range_m + 10.0);
    const PointCloud cloud = lidar_.scan(lidar_world, [&](double tt) { return world.ego_pose(tt); }, t, &world.ground,
                                         derive_seed(scene_seed, {2, static_cast<std::uint64_t>(k)}));
    out.times.scan_ms += ms_since(t_scan);
    out.scan.add(cloud, config_.lidar.rings);
    if (files) {
      auto t_write = Clock::now();
      write_pcd_bin(options_.dataroot + "/" + lidar_file, cloud);
      out.times.write_ms += ms_since(t_write);
    }

    // Annotations of the agents in range, counted on the scan as written (sensor -> ego -> global
    // with the records' own transforms; float32 points as in the file).
    auto t_count = Clock::now();
    const Eigen::Matrix3Xd global = cloud.transformed(sensor_to_global(record_pose(lidar_sd), sensor2ego[0])).xyz;
    const PointGrid grid(global, 2.0);
    std::vector<int> annotated, near;
    for (std::size_t a = 0; a < world.agents.size(); ++a) {
      const Agent& agent = world.agents[a];
      const Box truth = agent.box_at(t);
      if ((truth.center.head<2>() - ego_xy).norm() > range) continue;
      // The label: slack-enlarged, jittered per keyframe (annotation_model.hpp).
      Rng jitter(derive_seed(scene_seed, {6, static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(k)}));
      const Box box = annotation_box(truth, slack[a], config_.annotation, jitter);
      nuscenes::SampleAnnotation rec;
      rec.sample_token = T.sample[static_cast<std::size_t>(k)].token;
      rec.translation = vec3(box.center);
      rec.size = vec3(box.wlh);
      rec.rotation = to_wxyz(box.orientation);
      for (const auto& name : agent.attributes(t)) rec.attribute_tokens.push_back(shared_.attribute_token.at(name));
      // Count exactly as a reader of the tables would: the box rebuilt from the record.
      Box rbox;
      rbox.center = Eigen::Vector3d(rec.translation[0], rec.translation[1], rec.translation[2]);
      rbox.wlh = Eigen::Vector3d(rec.size[0], rec.size[1], rec.size[2]);
      rbox.orientation = quaternion_wxyz(rec.rotation);
      grid.gather(rbox.center, 0.5 * rbox.wlh.norm() + 0.01, near);
      Eigen::Matrix3Xd sub(3, static_cast<Eigen::Index>(near.size()));
      for (std::size_t i = 0; i < near.size(); ++i) sub.col(static_cast<Eigen::Index>(i)) = global.col(near[i]);
      rec.num_lidar_pts = count_points_in_box(rbox, sub);
      if (files) out.box_scaling.add(rbox, sub);  // (a realism figure; skipped for table-only presets)
      rec.num_radar_pts = 0;
      per_agent[a].push_back({k, rec});
      annotated.push_back(static_cast<int>(a));
    }
    out.times.count_ms += ms_since(t_count);

    // Cameras: each at its own timestamp and ego pose; rendered for masks, visibility and the image.
    std::vector<std::int64_t> visible(world.agents.size(), 0), unoccluded(world.agents.size(), 0);
    for (std::size_t c = 1; c <= 6; ++c) {
      const RigCamera& cam = rig_.cameras[c - 1];
      const std::int64_t tsc = ts + cam.timestamp_offset_us;
      const std::string image_file = file_name("samples", c, tsc, ".jpg");
      const std::size_t sd = add_sample_data(c, tsc, k, true, image_file, "jpg", cam.width, cam.height);
      const double tc = static_cast<double>(tsc - job.start_us) * 1e-6;
      // Table-only presets render a 1/8-scale view (only the visible fractions are needed).
      const int scale = files ? 1 : 8;
      RenderCamera model;
      model.intrinsic = cam.intrinsic;
      model.intrinsic.topRows<2>() /= scale;
      model.width = cam.width / scale;
      model.height = cam.height / scale;
      model.cam2global = record_pose(sd) * sensor2ego[c];
      auto t_render = Clock::now();
      const WorldSnapshot view_world = world.snapshot(tc, ego_xy, 150.0);
      RenderOptions render_options;
      render_options.appearance = images_;
      render_view_into(model, view_world, num_objects, render_options, view);
      out.times.render_ms += ms_since(t_render);
      for (int a : annotated) {
        visible[a] += view.visible_pixels[static_cast<std::size_t>(a)];
        unoccluded[a] += view.unoccluded_pixels[static_cast<std::size_t>(a)];
      }
      if (!files) continue;
      if (config_.output.masks) {
        auto t_seg = Clock::now();
        std::vector<ViewObject> objects(world.agents.size());
        const Eigen::Vector3d cam_pos = model.cam2global.translation();
        for (std::size_t a = 0; a < world.agents.size(); ++a) {
          objects[a].segmentor_class = world.agents[a].segmentor_class;
          objects[a].distance = (world.agents[a].box_at(tc).center - cam_pos).norm();
        }
        const double objects_ms = ms_since(t_seg);
        // One segmentor run per output.segmentor_sizes entry, each with the same parameters and the
        // same seed (common random numbers: the runs differ by the image size alone). The cameras'
        // own size segments the view rendered above; a smaller size renders the masks only, with
        // the intrinsics' first two rows scaled by W/W0 and H/H0 (contracts::CameraModel::of's
        // convention), and its pixel thresholds, sizes and noise are then in that image's pixels.
        const std::uint64_t seg_seed = derive_seed(scene_seed, {3, static_cast<std::uint64_t>(k), c});
        for (std::size_t s = 0; s < segmentor_sizes_.size(); ++s) {
          const auto [width, height] = segmentor_sizes_[s];
          const bool own = width == cam.width && height == cam.height;
          MaskSetStatistics& set = out.mask_sets[s];
          const RenderedView* seg_view = &view;
          if (!own) {
            const auto t_set_render = Clock::now();
            RenderCamera small = model;
            small.intrinsic.row(0) *= static_cast<double>(width) / cam.width;
            small.intrinsic.row(1) *= static_cast<double>(height) / cam.height;
            small.width = width;
            small.height = height;
            RenderOptions masks_only;
            masks_only.appearance = false;
            render_view_into(small, view_world, num_objects, masks_only, set_view);
            seg_view = &set_view;
            set.render_ms += ms_since(t_set_render);
          }
          const auto t_set_seg = Clock::now();
          SegmentorOutput seg = simulate_segmentor_with_sources(*seg_view, objects, seg_params, seg_seed);
          seg.masks.sample_data_token = T.sample_data[sd].token.str();
          seg.masks.width = width;
          seg.masks.height = height;
          const double seg_ms = ms_since(t_set_seg);
          if (own) out.times.segment_ms += objects_ms + seg_ms;
          set.segment_ms += own ? objects_ms + seg_ms : seg_ms;
          const std::string path = own ? masks::mask_path_for(image_file) : masks::mask_path_for(image_file, width, height);
          pending_masks.push_back({options_.dataroot + "/" + path, std::move(seg.masks), std::move(seg.source_agent), k, s});
        }
      }
      if (images_) {
        auto t_jpeg = Clock::now();
        ImageOptions image_options;
        image_options.jpeg_quality = config_.output.jpeg_quality;
        write_view_jpeg(options_.dataroot + "/" + image_file, view, image_options);
        out.times.jpeg_ms += ms_since(t_jpeg);
      }
    }
    for (std::size_t c = 7; c < sensors.size(); ++c) {  // radar keyframes (table-only presets)
      const std::int64_t tsr = ts - 7000 * static_cast<std::int64_t>(c - 6);
      add_sample_data(c, tsr, k, true, file_name("samples", c, tsr, ".pcd"), "pcd", 0, 0);
    }
    for (int a : annotated) {
      auto& rec = per_agent[static_cast<std::size_t>(a)].back().record;
      const double fraction = unoccluded[a] > 0 ? double(visible[a]) / double(unoccluded[a]) : 0.0;
      rec.visibility_token = visibility_token(fraction);
    }
    ++out.times.keyframes;
  }

  // Table-only presets: the sweeps between keyframes at the real sensor rates (no files):
  // LIDAR_TOP 20 Hz, cameras 12 Hz, radars 13 Hz; a sweep belongs to the nearest keyframe's sample.
  if (!files) {
    for (int k = 0; k + 1 < job.keyframes; ++k) {
      const std::int64_t ts = T.sample[static_cast<std::size_t>(k)].timestamp;
      for (int j = 1; j <= 9; ++j)
        add_sample_data(0, ts + j * 50000, j < 5 ? k : k + 1, false, file_name("sweeps", 0, ts + j * 50000, pcd_ext), "pcd", 0, 0);
      for (std::size_t c = 1; c <= 6; ++c) {
        const std::int64_t t0 = ts + rig_.cameras[c - 1].timestamp_offset_us;
        for (int j = 1; j <= 5; ++j) {
          const std::int64_t tj = t0 + j * 83333;
          add_sample_data(c, tj, j < 3 ? k : k + 1, false, file_name("sweeps", c, tj, ".jpg"), "jpg", 1600, 900);
        }
      }
      for (std::size_t c = 7; c < sensors.size(); ++c) {
        const int n = k % 2 == 0 ? 6 : 5;
        for (int j = 1; j <= n; ++j) {
          const std::int64_t tj = ts + j * kKeyframeUs / (n + 1);
          add_sample_data(c, tj, 2 * j <= n ? k : k + 1, false, file_name("sweeps", c, tj, ".pcd"), "pcd", 0, 0);
        }
      }
    }
    const std::int64_t ts_last = T.sample.back().timestamp;
    for (int j = 1; j <= job.extra_lidar_sweeps; ++j)
      add_sample_data(0, ts_last + j * 50000, job.keyframes - 1, false, file_name("sweeps", 0, ts_last + j * 50000, pcd_ext), "pcd", 0, 0);
  }
  // prev / next along each channel in time order.
  {
    std::vector<std::vector<std::size_t>> by_channel(sensors.size());
    for (std::size_t i = 0; i < T.sample_data.size(); ++i) by_channel[sd_channel[i]].push_back(i);
    for (auto& list : by_channel) {
      std::stable_sort(list.begin(), list.end(), [&](std::size_t a, std::size_t b) { return T.sample_data[a].timestamp < T.sample_data[b].timestamp; });
      for (std::size_t i = 1; i < list.size(); ++i) {
        T.sample_data[list[i]].prev = T.sample_data[list[i - 1]].token;
        T.sample_data[list[i - 1]].next = T.sample_data[list[i]].token;
      }
    }
  }

  // Instances: one per run of consecutive annotated keyframes of an agent that is seen at least once.
  std::vector<std::map<int, Token>> annotation_of(world.agents.size());  // agent -> keyframe -> token
  for (std::size_t a = 0; a < world.agents.size(); ++a) {
    const auto& list = per_agent[a];
    std::size_t begin = 0;
    while (begin < list.size()) {
      std::size_t end = begin + 1;
      while (end < list.size() && list[end].keyframe == list[end - 1].keyframe + 1) ++end;
      // Annotators follow an object from its first to its last frame with LiDAR points: leading
      // and trailing frames without points are not annotated, frames in between are (occlusions).
      const std::size_t run_end = end;
      while (begin < end && list[begin].record.num_lidar_pts == 0) ++begin;
      while (end > begin && list[end - 1].record.num_lidar_pts == 0) --end;
      if (begin < end) {
        nuscenes::Instance inst;
        inst.token = tokens_("instance", scene_idx, T.instance.size());
        inst.category_token = shared_.category_token.at(world.agents[a].category);
        inst.nbr_annotations = static_cast<int>(end - begin);
        for (std::size_t i = begin; i < end; ++i) {
          nuscenes::SampleAnnotation rec = list[i].record;
          rec.token = tokens_("sample_annotation", scene_idx, T.sample_annotation.size());
          rec.instance_token = inst.token;
          annotation_of[a][list[i].keyframe] = rec.token;
          if (i > begin) {
            rec.prev = T.sample_annotation.back().token;
            T.sample_annotation.back().next = rec.token;
          }
          T.sample_annotation.push_back(rec);
        }
        inst.first_annotation_token = T.sample_annotation[T.sample_annotation.size() - (end - begin)].token;
        inst.last_annotation_token = T.sample_annotation.back().token;
        T.instance.push_back(inst);
      }
      begin = run_end;
    }
  }
  // The mask files, each mask naming the annotation of the agent it shows (none for a false
  // positive or an agent not annotated at that keyframe).
  auto t_write = Clock::now();
  for (PendingMasks& m : pending_masks) {
    for (std::size_t i = 0; i < m.file.instances.size(); ++i) {
      const int a = m.source_agent[i];
      if (a < 0) continue;
      const auto& tokens = annotation_of[static_cast<std::size_t>(a)];
      if (const auto it = tokens.find(m.keyframe); it != tokens.end()) m.file.instances[i].annotation = it->second.str();
    }
    masks::write_mask_file(m.path, m.file);
    MaskSetStatistics& set = out.mask_sets[m.set];
    ++set.files;
    set.masks += static_cast<long>(m.file.instances.size());
    for (const auto& inst : m.file.instances) ++set.masks_per_label[inst.label];
    set.bytes += std::filesystem::file_size(m.path);
  }
  out.times.write_ms += ms_since(t_write);
  T.scene.push_back(scene);
  return out;
}

}  // namespace sot::synth
