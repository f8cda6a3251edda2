#include "src/trackers/m2track_style/registration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace sot::trackers::m2track {

Eigen::Vector3d Motion::apply(const Eigen::Vector3d& p) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * p.x() - s * p.y() + t.x(), s * p.x() + c * p.y() + t.y(), p.z() + t.z()};
}

bool Motion::finite() const { return t.allFinite() && std::isfinite(yaw); }

namespace {

// Geman-McClure: rho(r) = r^2 / (k^2 + r^2) (0..1), IRLS weight w = k^4 / (k^2 + r^2)^2.
double gm_cost(double r2, double k2) { return r2 / (k2 + r2); }
double gm_weight(double r2, double k2) {
  const double d = k2 + r2;
  return (k2 * k2) / (d * d);
}

// The radius of step i: max_distance at the first, min_distance at the last.
double radius_at(const RegistrationSettings& s, int i) {
  if (s.iterations <= 1) return s.min_distance;
  const double f = static_cast<double>(i) / static_cast<double>(s.iterations - 1);
  return s.max_distance + (s.min_distance - s.max_distance) * f;
}

}  // namespace

RegistrationResult score_motion(const Eigen::Matrix3Xd& source, const VoxelIndex& target_index, const Motion& motion,
                                const RegistrationSettings& settings) {
  RegistrationResult r;
  r.motion = motion;
  if (source.cols() == 0) return r;
  const double radius = settings.min_distance;
  const double k = settings.kernel_scale * settings.min_distance / settings.max_distance;
  const double k2 = k * k;
  double cost = 0;
  for (Eigen::Index i = 0; i < source.cols(); ++i) {
    const Neighbour n = target_index.nearest(motion.apply(source.col(i)), radius);
    if (n.index >= 0) {
      ++r.inliers;
      cost += gm_cost(n.squared_distance, k2);
    } else {
      cost += 1.0;  // no correspondence: the kernel's limit
    }
  }
  r.mean_cost = cost / static_cast<double>(source.cols());
  return r;
}

Motion coarse_start(const Eigen::Matrix3Xd& source, const VoxelIndex& target_index, const Motion& prior,
                    const CoarseSearch& search) {
  if (!(search.step > 0) || source.cols() == 0 || !prior.finite()) return prior;
  const Eigen::Index n = std::min<Eigen::Index>(source.cols(), std::max(1, search.points));
  Eigen::Matrix3Xd sample(3, n);
  for (Eigen::Index i = 0; i < n; ++i) sample.col(i) = source.col(i * source.cols() / n);
  const double radius = search.step, k2 = search.step * search.step / 4;
  const int nx = static_cast<int>(std::floor(search.range_x / search.step + 1e-9));
  const int ny = static_cast<int>(std::floor(search.range_y / search.step + 1e-9));
  Motion best = prior;
  double best_cost = std::numeric_limits<double>::infinity(), best_off = 0;
  for (int i = -nx; i <= nx; ++i) {
    for (int j = -ny; j <= ny; ++j) {
      Motion m = prior;
      m.t.x() += i * search.step;
      m.t.y() += j * search.step;
      double cost = 0;
      for (Eigen::Index c = 0; c < n; ++c) {
        const Neighbour nb = target_index.nearest(m.apply(sample.col(c)), radius);
        cost += nb.index >= 0 ? gm_cost(nb.squared_distance, k2) : 1.0;
      }
      const double off = static_cast<double>(i * i + j * j);
      if (cost < best_cost || (cost == best_cost && off < best_off)) {
        best_cost = cost;
        best_off = off;
        best = m;
      }
    }
  }
  return best;
}

RegistrationResult register_points(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                                   const VoxelIndex& target_index, const Motion& initial,
                                   const RegistrationSettings& settings) {
  const Motion start = initial.finite() ? initial : Motion{};
  Motion m = start;
  int done = 0;
  if (source.cols() > 0 && target.cols() > 0) {
    for (int it = 0; it < settings.iterations; ++it) {
      const double radius = radius_at(settings, it);
      const double k = settings.kernel_scale * radius / settings.max_distance;
      const double k2 = k * k;
      Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
      Eigen::Vector4d g = Eigen::Vector4d::Zero();
      const double c = std::cos(m.yaw), s = std::sin(m.yaw);
      int used = 0;
      for (Eigen::Index i = 0; i < source.cols(); ++i) {
        const Eigen::Vector3d p = source.col(i);
        const Eigen::Vector3d moved = m.apply(p);
        const Neighbour n = target_index.nearest(moved, radius);
        if (n.index < 0) continue;
        const Eigen::Vector3d r = moved - target.col(n.index);
        const double w = gm_weight(n.squared_distance, k2);
        // d(moved)/d(tx, ty, tz, yaw)
        Eigen::Matrix<double, 3, 4> J = Eigen::Matrix<double, 3, 4>::Zero();
        J(0, 0) = J(1, 1) = J(2, 2) = 1.0;
        J(0, 3) = -s * p.x() - c * p.y();
        J(1, 3) = c * p.x() - s * p.y();
        H.noalias() += w * J.transpose() * J;
        g.noalias() += w * J.transpose() * r;
        ++used;
      }
      if (used < 3) break;
      // The motion prior as a quadratic penalty (a MAP step): few points move the motion little,
      // and a flat direction (one visible face) stays at the prior.
      const Eigen::Vector4d lambda(settings.prior_stiffness_xy, settings.prior_stiffness_xy, settings.prior_stiffness_z,
                                   settings.prior_stiffness_yaw);
      const Eigen::Vector4d off(m.t.x() - start.t.x(), m.t.y() - start.t.y(), m.t.z() - start.t.z(), m.yaw - start.yaw);
      H.diagonal() += lambda + Eigen::Vector4d::Constant(1e-6);
      g += lambda.cwiseProduct(off);
      for (int d : {2, 3}) {
        if ((d == 2 && settings.estimate_z) || (d == 3 && settings.estimate_yaw)) continue;
        H.row(d).setZero();
        H.col(d).setZero();
        H(d, d) = 1;
        g(d) = 0;
      }
      const Eigen::Vector4d step = -H.ldlt().solve(g);
      if (!step.allFinite()) break;
      Motion next = m;
      next.t += step.head<3>();
      next.yaw += std::clamp(step(3), -settings.max_yaw_step, settings.max_yaw_step);
      if (!next.finite()) break;
      m = next;
      done = it + 1;
      if (step.head<3>().norm() < settings.converged_step && std::abs(step(3)) < settings.converged_step) break;
    }
  }
  RegistrationResult r = score_motion(source, target_index, m, settings);
  r.iterations = done;
  return r;
}

}  // namespace sot::trackers::m2track
