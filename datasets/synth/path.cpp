#include "datasets/synth/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sot::synth {

Polyline::Polyline(std::vector<Eigen::Vector2d> points) : pts_(std::move(points)) {
  s_.resize(pts_.size());
  for (std::size_t i = 0; i < pts_.size(); ++i) s_[i] = i == 0 ? 0.0 : s_[i - 1] + (pts_[i] - pts_[i - 1]).norm();
}

Pose2 Polyline::at(double s) const {
  Pose2 pose;
  if (pts_.size() < 2) {
    if (!pts_.empty()) pose.position = pts_[0];
    return pose;
  }
  std::size_t i = 0;
  if (s <= 0.0) {
    i = 0;
  } else if (s >= s_.back()) {
    i = pts_.size() - 2;
  } else {
    i = static_cast<std::size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin()) - 1;
    i = std::min(i, pts_.size() - 2);
  }
  const Eigen::Vector2d d = pts_[i + 1] - pts_[i];
  const double len = std::max(1e-12, s_[i + 1] - s_[i]);
  pose.position = pts_[i] + d * ((s - s_[i]) / len);
  pose.heading = std::atan2(d.y(), d.x());
  return pose;
}

Pose2 Polyline::at_smooth(double s) const {
  Pose2 pose = at(s);
  const Eigen::Vector2d d = at(s + 0.5).position - at(s - 0.5).position;
  if (d.squaredNorm() > 1e-18) pose.heading = std::atan2(d.y(), d.x());
  return pose;
}

Polyline Polyline::offset(double left) const {
  std::vector<Eigen::Vector2d> out(pts_.size());
  for (std::size_t i = 0; i < pts_.size(); ++i) {
    Eigen::Vector2d t = Eigen::Vector2d::Zero();
    if (i + 1 < pts_.size()) t += (pts_[i + 1] - pts_[i]).normalized();
    if (i > 0) t += (pts_[i] - pts_[i - 1]).normalized();
    t.normalize();
    out[i] = pts_[i] + left * Eigen::Vector2d(-t.y(), t.x());
  }
  return Polyline(std::move(out));
}

double Polyline::distance(const Eigen::Vector2d& q) const {
  double best = std::numeric_limits<double>::infinity();
  if (pts_.size() == 1) return (q - pts_[0]).norm();
  for (std::size_t i = 0; i + 1 < pts_.size(); ++i) {
    const Eigen::Vector2d a = pts_[i], d = pts_[i + 1] - a;
    const double len2 = d.squaredNorm();
    const double u = len2 > 0 ? std::clamp((q - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + u * d - q).norm());
  }
  return best;
}

double Polyline::min_radius(double s0, double s1) const {
  double best = std::numeric_limits<double>::infinity();
  for (double s = s0; s < s1; s += 1.0) {
    const double h0 = at(s).heading, h1 = at(s + 2.0).heading;
    double dh = std::abs(std::remainder(h1 - h0, 2.0 * M_PI));
    if (dh > 1e-6) best = std::min(best, 2.0 / dh);
  }
  return best;
}

PathBuilder::PathBuilder(const Pose2& start) : pose_(start) { points_.push_back(start.position); }

PathBuilder& PathBuilder::straight(double length) {
  const int n = std::max(1, static_cast<int>(std::ceil(length / 5.0)));
  const Eigen::Vector2d dir(std::cos(pose_.heading), std::sin(pose_.heading));
  const Eigen::Vector2d p0 = pose_.position;
  for (int i = 1; i <= n; ++i) points_.push_back(p0 + dir * (length * i / n));
  pose_.position = points_.back();
  length_ += length;
  return *this;
}

PathBuilder& PathBuilder::arc(double radius, double angle) {
  const double sign = angle >= 0 ? 1.0 : -1.0;
  const Eigen::Vector2d left(-std::sin(pose_.heading), std::cos(pose_.heading));
  const Eigen::Vector2d centre = pose_.position + sign * radius * left;
  const double arc_len = radius * std::abs(angle);
  const int n = std::max(2, static_cast<int>(std::ceil(arc_len / 1.0)));
  const double h0 = pose_.heading;
  for (int i = 1; i <= n; ++i) {
    const double h = h0 + angle * i / n;
    // Position on the circle: centre - sign * radius * left(h).
    points_.push_back(centre - sign * radius * Eigen::Vector2d(-std::sin(h), std::cos(h)));
  }
  pose_.position = points_.back();
  pose_.heading = h0 + angle;
  length_ += arc_len;
  return *this;
}

Motion Motion::still(double s0) {
  Motion m;
  m.s_ = {s0};
  return m;
}

double Motion::s(double t) const {
  if (s_.size() == 1) return s_[0];
  const double u = (t - t0_) / dt_;
  if (u <= 0) return s_.front();
  const auto i = static_cast<std::size_t>(u);
  if (i + 1 >= s_.size()) return s_.back();
  const double f = u - static_cast<double>(i);
  return s_[i] + f * (s_[i + 1] - s_[i]);
}

double SpeedProfile::operator()(double t) const {
  if (knots.empty()) return 0.0;
  if (t <= knots.front().first) return knots.front().second;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    if (t <= knots[i + 1].first) {
      const auto [t0, v0] = knots[i];
      const auto [t1, v1] = knots[i + 1];
      return t1 > t0 ? v0 + (v1 - v0) * (t - t0) / (t1 - t0) : v1;
    }
  }
  return knots.back().second;
}

}  // namespace sot::synth
