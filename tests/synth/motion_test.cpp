// Agent motion: physical limits per category, motion that is not degenerate (speeds and
// headings change), moving shares near the preset's, on worlds of the tiny preset.
#include <cstdio>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "datasets/synth/config.hpp"
#include "datasets/synth/random.hpp"
#include "datasets/synth/world.hpp"
#include "src/core/transform.hpp"

namespace {

using sot::synth::Agent;

constexpr double kDuration = 20.0, kStep = 0.5;  // keyframe interval [s]

std::vector<sot::synth::SceneWorld> worlds(const sot::synth::GeneratorConfig& c, int n) {
  std::vector<sot::synth::SceneWorld> out;
  for (int i = 0; i < n; ++i)
    out.push_back(sot::synth::build_scene_world(c.world, sot::synth::derive_seed(7, {static_cast<std::uint64_t>(i)}), kDuration, c.motion));
  return out;
}

std::string kind(const Agent& a) {
  if (a.category.rfind("human.pedestrian", 0) == 0) return "pedestrian";
  if (a.category == "vehicle.bicycle") return "bicycle";
  return "vehicle";
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// Per-step (0.5 s) speed, acceleration, heading change of the true box of every moving agent.
struct Steps {
  std::vector<double> speed, accel, dyaw_deg, curvature, speed_change;
};

std::map<std::string, Steps> steps_of(const std::vector<sot::synth::SceneWorld>& ws) {
  std::map<std::string, Steps> out;
  for (const auto& w : ws)
    for (const Agent& a : w.agents) {
      if (!a.moving_behaviour() || a.category.rfind("vehicle.construction", 0) == 0) continue;
      Steps& s = out[kind(a)];
      double v_prev = -1.0;
      for (double t = 0.0; t + kStep <= kDuration; t += kStep) {
        const sot::Box b0 = a.box_at(t), b1 = a.box_at(t + kStep);
        const double dist = (b1.center - b0.center).head<2>().norm(), v = dist / kStep;
        const double dyaw = std::abs(sot::wrap_angle(b1.yaw() - b0.yaw()));
        s.speed.push_back(v);
        s.dyaw_deg.push_back(dyaw * 180.0 / M_PI);
        if (dist > 1.0) s.curvature.push_back(dyaw / dist);
        if (v_prev >= 0.0) {
          s.accel.push_back(std::abs(v - v_prev) / kStep);
          s.speed_change.push_back(std::abs(v - v_prev));
        }
        v_prev = v;
      }
    }
  return out;
}

TEST(Motion, PhysicalLimitsPerCategory) {
  const auto c = sot::synth::builtin_preset("tiny");
  const auto st = steps_of(worlds(c, 6));
  const auto& m = c.motion;
  ASSERT_TRUE(st.count("vehicle") && st.count("pedestrian") && st.count("bicycle"));
  const double max_v_vehicle = *std::max_element(st.at("vehicle").speed.begin(), st.at("vehicle").speed.end());
  const double max_a_vehicle = *std::max_element(st.at("vehicle").accel.begin(), st.at("vehicle").accel.end());
  const double max_k_vehicle = *std::max_element(st.at("vehicle").curvature.begin(), st.at("vehicle").curvature.end());
  EXPECT_LE(max_v_vehicle, m.vehicle_max_speed_mps);
  EXPECT_LE(max_a_vehicle, m.vehicle_max_accel_mps2);
  EXPECT_LE(max_k_vehicle, 1.0 / m.vehicle_min_turn_radius_m);
  EXPECT_LE(*std::max_element(st.at("bicycle").speed.begin(), st.at("bicycle").speed.end()), m.cycle_max_speed_mps);
  const auto& ped = st.at("pedestrian");
  EXPECT_LE(*std::max_element(ped.speed.begin(), ped.speed.end()), m.pedestrian_max_speed_mps);
  EXPECT_LE(*std::max_element(ped.accel.begin(), ped.accel.end()), m.pedestrian_max_accel_mps2);
  EXPECT_LE(*std::max_element(ped.dyaw_deg.begin(), ped.dyaw_deg.end()) / kStep, m.pedestrian_max_turn_rate_dps);
  // The limits bind: the fastest moves come near them (a model that never moves would pass the above).
  EXPECT_GT(max_v_vehicle, 0.5 * m.vehicle_max_speed_mps);
  EXPECT_GT(*std::max_element(ped.speed.begin(), ped.speed.end()), 1.2);
}

TEST(Motion, SpeedsAndHeadingsChange) {
  const auto st = steps_of(worlds(sot::synth::builtin_preset("tiny"), 6));
  const auto& ped = st.at("pedestrian");
  // Walkers wander: heading and speed change from step to step (old model: 90% quantile 0 and 0).
  EXPECT_GT(quantile(ped.dyaw_deg, 0.5), 1.0);
  EXPECT_GT(quantile(ped.dyaw_deg, 0.9), 4.0);
  EXPECT_GT(quantile(ped.speed_change, 0.9), 0.05);
  // Some stop (pauses) and some turn back.
  EXPECT_GT(std::count_if(ped.speed.begin(), ped.speed.end(), [](double v) { return v < 0.1; }), 0);
  EXPECT_GT(std::count_if(ped.dyaw_deg.begin(), ped.dyaw_deg.end(), [](double d) { return d > 20.0; }), 0);
  // Vehicles change speed and heading while they drive (lane wander, lane changes, curves).
  const auto& veh = st.at("vehicle");
  std::vector<double> driving_dyaw;
  for (std::size_t i = 0; i < veh.speed.size(); ++i)
    if (veh.speed[i] > 1.0) driving_dyaw.push_back(veh.dyaw_deg[i]);
  EXPECT_GT(quantile(driving_dyaw, 0.5), 0.05);
  EXPECT_GT(quantile(veh.speed_change, 0.9), 0.1);
  const auto& bike = st.at("bicycle");
  EXPECT_GT(quantile(bike.dyaw_deg, 0.5), 0.3);
}

// Share of a class's agents that move at some time, over several worlds.
std::map<std::string, double> moving_shares(const std::vector<sot::synth::SceneWorld>& ws) {
  std::map<std::string, std::pair<long, long>> n;
  for (const auto& w : ws)
    for (const Agent& a : w.agents) {
      std::string cls;
      if (a.category == "vehicle.car") cls = "car";
      else if (a.category == "human.pedestrian.adult" || a.category == "human.pedestrian.child") cls = "pedestrian";
      else continue;
      bool moves = false;
      for (double t = 0.0; t + kStep <= kDuration && !moves; t += kStep) moves = (a.box_at(t + kStep).center - a.box_at(t).center).norm() > 0.05;
      n[cls].first += moves;
      n[cls].second += 1;
    }
  std::map<std::string, double> out;
  for (const auto& [k, v] : n) out[k] = double(v.first) / double(v.second);
  return out;
}

TEST(Motion, MovingSharesFollowThePreset) {
  auto c = sot::synth::builtin_preset("tiny");
  const auto base = moving_shares(worlds(c, 12));
  // Cars: some platoon vehicles wait at a light for the whole scene, so the share of cars seen to
  // move is not exactly the preset's share of movers.
  EXPECT_NEAR(base.at("car"), c.motion.car_moving_share, 0.15);
  EXPECT_NEAR(base.at("pedestrian"), c.motion.pedestrian_moving_share, 0.1);
  c.motion.car_moving_share = 0.2;
  c.motion.pedestrian_moving_share = 0.3;
  const auto changed = moving_shares(worlds(c, 12));
  EXPECT_LT(changed.at("car"), base.at("car") - 0.15);
  EXPECT_NEAR(changed.at("pedestrian"), 0.3, 0.1);
}

TEST(Motion, SameSeedSameWorld) {
  const auto c = sot::synth::builtin_preset("tiny");
  const auto a = sot::synth::build_scene_world(c.world, 5, kDuration, c.motion), b = sot::synth::build_scene_world(c.world, 5, kDuration, c.motion);
  ASSERT_EQ(a.agents.size(), b.agents.size());
  for (std::size_t i = 0; i < a.agents.size(); ++i)
    for (double t : {0.0, 7.3, 19.5}) {
      ASSERT_EQ(a.agents[i].box_at(t).center, b.agents[i].box_at(t).center);
      ASSERT_EQ(a.agents[i].box_at(t).yaw(), b.agents[i].box_at(t).yaw());
    }
}

}  // namespace
