#include "datasets/synth/lidar.hpp"

#include <algorithm>
#include <cmath>

#include "datasets/synth/random.hpp"

namespace sot::synth {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Candidate {
  double near;  // lower bound of the distance to the primitive [m]
  int prim;
  int ring_lo, ring_hi;
};

// Intensities of rays without a return in the real scan (values and counts; PROTOCOL section 1).
constexpr int kNoReturnIntensity[][2] = {{3, 1330}, {9, 775}, {17, 576}, {11, 375}, {10, 277}, {1, 225},
                                         {100, 108}, {4, 64}, {8, 33}, {6, 24}, {22, 19}, {2, 16}};

float no_return_intensity(Rng& rng) {
  int total = 0;
  for (const auto& v : kNoReturnIntensity) total += v[1];
  int u = static_cast<int>(rng.uniform() * total);
  for (const auto& v : kNoReturnIntensity) {
    if (u < v[1]) return static_cast<float>(v[0]);
    u -= v[1];
  }
  return 3.0f;
}

}  // namespace

LidarSimulator::LidarSimulator(const LidarParams& params, const Rig& rig)
    : params_(params), lidar2ego_(make_transform(rig.lidar_translation, rig.lidar_rotation)) {
  const int R = params_.rings, N = params_.azimuth_steps;
  elevations_.resize(R);
  for (int k = 0; k < R; ++k)
    elevations_[k] = (params_.elevation_min_deg + (params_.elevation_max_deg - params_.elevation_min_deg) * k / (R - 1)) * kDeg;
  dirs_.resize(static_cast<std::size_t>(R) * N);
  body_t_.assign(dirs_.size(), -1.0f);
  body_refl_.assign(dirs_.size(), 0.0f);
  body_cos_.assign(dirs_.size(), 0.0f);
  const Eigen::Vector3d origin_ego = lidar2ego_.translation();
  for (int j = 0; j < N; ++j) {
    const double az = azimuth(j);
    for (int k = 0; k < R; ++k) {
      const std::size_t i = static_cast<std::size_t>(j) * R + k;
      const double e = elevations_[k];
      dirs_[i] = Eigen::Vector3d(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), std::sin(e));
      const Eigen::Vector3d d_ego = lidar2ego_.linear() * dirs_[i];
      double best = -1.0;
      for (const Primitive& p : rig.ego_body) {
        const double t = intersect(p, origin_ego, d_ego, 0.05);
        if (t > 0 && (best < 0 || t < best)) {
          best = t;
          body_refl_[i] = p.reflectivity;
          body_cos_[i] = static_cast<float>(std::abs(outward_normal(p, origin_ego + t * d_ego).dot(d_ego)));
        }
      }
      body_t_[i] = static_cast<float>(best);
    }
  }
}

double LidarSimulator::azimuth(int step) const {
  return params_.start_azimuth_deg * kDeg - 2.0 * M_PI * step / params_.azimuth_steps;
}

PointCloud LidarSimulator::scan(const WorldSnapshot& world, const std::function<Transform(double)>& ego_pose, double t,
                                const GroundMap* ground, std::uint64_t seed) const {
  const int R = params_.rings, N = params_.azimuth_steps;
  const double sweep = params_.simulate_rotation ? params_.sweep_duration_s : 0.0;
  Rng rng(seed);

  // Ego poses of every firing, and the frame the points are written in (the scan timestamp).
  std::vector<Transform> sensor(N);
  std::vector<Transform> ego(N);
  for (int j = 0; j < N; ++j) {
    ego[j] = ego_pose(t - sweep * (N - 1 - j) / N);
    sensor[j] = ego[j] * lidar2ego_;
  }
  const Transform out_inv = (ego_pose(t) * lidar2ego_).inverse();
  const Transform mid = ego_pose(t - 0.5 * sweep) * lidar2ego_;
  const Transform mid_inv = mid.inverse();
  const double travel = (sensor.front().translation() - sensor.back().translation()).norm() + 0.05;
  const double dyaw = Eigen::AngleAxisd(sensor.front().linear().transpose() * sensor.back().linear()).angle();

  // Bin the primitives by firing step (azimuth) and ring (elevation), nearest first.
  const double d_step = 2.0 * M_PI / N;
  const double e_lo = elevations_.front(), e_hi = elevations_.back(), d_ring = (e_hi - e_lo) / (R - 1);
  const auto& prims = world.primitives;
  std::vector<Candidate> cands;
  std::vector<std::vector<int>> bins(N);
  std::vector<Eigen::Matrix3d> inv_rot(prims.size());
  for (std::size_t pi = 0; pi < prims.size(); ++pi) {
    const Primitive& p = prims[pi];
    const double rho = bounding_radius(p) + travel;
    const Eigen::Vector3d q = mid_inv * p.pose.translation();
    const double dist = q.norm(), dh = std::hypot(q.x(), q.y());
    if (dist - rho > params_.max_range_m) continue;
    int ring_lo = 0, ring_hi = R - 1;
    if (dist > rho) {
      const double el = std::atan2(q.z(), dh), half = std::asin(std::min(1.0, rho / dist)) + 0.03;
      if (el + half < e_lo || el - half > e_hi) continue;
      ring_lo = std::clamp(static_cast<int>(std::floor((el - half - e_lo) / d_ring)), 0, R - 1);
      ring_hi = std::clamp(static_cast<int>(std::ceil((el + half - e_lo) / d_ring)), 0, R - 1);
    }
    inv_rot[pi] = p.pose.linear().transpose();
    const int ci = static_cast<int>(cands.size());
    cands.push_back({std::max(0.0, dist - rho), static_cast<int>(pi), ring_lo, ring_hi});
    if (dh <= rho + 0.05) {
      for (auto& b : bins) b.push_back(ci);
      continue;
    }
    const double az = std::atan2(q.y(), q.x()), half = std::asin(std::min(1.0, rho / dh)) + dyaw + 2.0 * d_step;
    const double jc = (params_.start_azimuth_deg * kDeg - az) / d_step;
    const int j0 = static_cast<int>(std::floor(jc - half / d_step)), j1 = static_cast<int>(std::ceil(jc + half / d_step));
    for (int j = j0; j <= std::min(j1, j0 + N - 1); ++j) bins[((j % N) + N) % N].push_back(ci);
  }
  for (auto& b : bins) std::sort(b.begin(), b.end(), [&](int a, int c) { return cands[a].near < cands[c].near || (cands[a].near == cands[c].near && a < c); });

  PointCloud cloud;
  cloud.xyz.resize(3, static_cast<Eigen::Index>(R) * N);
  cloud.intensity.resize(static_cast<std::size_t>(R) * N);
  cloud.ring.resize(static_cast<std::size_t>(R) * N);
  const double det_ref = params_.detection_range_m * params_.detection_range_m;
  for (int j = 0; j < N; ++j) {
    const Transform& S = sensor[j];
    const Eigen::Vector3d o = S.translation();
    for (int k = 0; k < R; ++k) {
      const std::size_t i = static_cast<std::size_t>(j) * R + k;
      const Eigen::Vector3d d = S.linear() * dirs_[i];
      double best = params_.max_range_m;
      int hit = -2;  // -2 none, -1 ground, >= 0 primitive
      float refl = 0.0f;
      double cos_inc = 1.0;
      if (body_t_[i] > 0) {
        best = body_t_[i];
        hit = -3;
        refl = body_refl_[i];
        cos_inc = body_cos_[i];
      } else {
        if (d.z() < -1e-9) {
          const double tg = (world.ground_z - o.z()) / d.z();
          if (tg < best) best = tg, hit = -1;
        }
        for (int ci : bins[j]) {
          const Candidate& c = cands[ci];
          if (c.near >= best) break;
          if (k < c.ring_lo || k > c.ring_hi) continue;
          const Primitive& p = prims[c.prim];
          const Eigen::Matrix3d& rt = inv_rot[c.prim];
          const double th = intersect_local(p.kind, p.half_extents, rt * (o - p.pose.translation()), rt * d, 1e-3);
          if (th > 0 && th < best) best = th, hit = c.prim;
        }
        if (hit == -1) {
          const Eigen::Vector3d g = o + best * d;
          refl = ground ? ground_reflectivity(ground->at(g.x(), g.y())) : 0.08f;
          cos_inc = std::abs(d.z());
        } else if (hit >= 0) {
          refl = prims[hit].reflectivity;
          cos_inc = std::abs(outward_normal(prims[hit], o + best * d).dot(d));
        }
      }
      bool returned = hit != -2;
      const double shape = 0.35 + 0.65 * cos_inc;
      if (returned && hit != -3) {
        // Detection: the return's strength falls with range squared; dark or grazing surfaces drop out first.
        const double strength = det_ref / (best * best) * (refl / 0.1) * shape;
        returned = rng.uniform() < 1.0 - std::exp(-strength);
        if (rng.uniform() < params_.dropout_prob) returned = false;
      }
      Eigen::Vector3d p_out;
      float intensity;
      if (returned) {
        const double range = std::max(0.05, best + rng.normal(0.0, params_.range_noise_m));
        p_out = out_inv * (o + range * d);
        intensity = static_cast<float>(std::clamp(
            std::round(params_.intensity_scale * refl * shape * std::exp(rng.normal(0.0, params_.intensity_noise_sd))), 0.0, 255.0));
      } else {
        p_out = out_inv * o;  // no return: the sensor origin at firing time
        intensity = no_return_intensity(rng);
      }
      for (int a = 0; a < 3; ++a) cloud.xyz(a, static_cast<Eigen::Index>(i)) = static_cast<double>(static_cast<float>(p_out[a]));
      cloud.intensity[i] = intensity;
      cloud.ring[i] = static_cast<float>(k);
    }
  }
  return cloud;
}

}  // namespace sot::synth
