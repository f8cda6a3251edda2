// Camera renderer against a per-pixel ray-casting oracle on small images: silhouettes, z-order,
// depth of walls and ground, near-plane clipping, occlusion counts.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "datasets/synth/camera_view.hpp"

namespace sot::synth {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A 160x90 camera (the nuScenes front camera scaled by 1/10) at 1.5 m, looking along global +x.
RenderCamera test_camera(int width = 160, int height = 90) {
  RenderCamera cam;
  cam.width = width;
  cam.height = height;
  cam.intrinsic << 126.6, 0.0, width / 2.0, 0.0, 126.6, height / 2.0, 0.0, 0.0, 1.0;
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);  // camera x (right) = global -y
  R.col(1) = Eigen::Vector3d(0, 0, -1);  // camera y (down)  = global -z
  R.col(2) = Eigen::Vector3d(1, 0, 0);   // camera z (ahead) = global +x
  cam.cam2global = Transform::Identity();
  cam.cam2global.linear() = R;
  cam.cam2global.translation() = Eigen::Vector3d(0, 0, 1.5);
  return cam;
}

Primitive box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double yaw, int object) {
  Primitive p;
  p.kind = Primitive::Kind::Cuboid;
  p.pose = Transform::Identity();
  p.pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.pose.translation() = centre;
  p.half_extents = half;
  p.object = object;
  return p;
}

// Exact ray tests in the primitive frame (the oracle).
double ray_local(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d& h = p.half_extents;
  if (p.kind == Primitive::Kind::Cuboid) {
    double t0 = -kInf, t1 = kInf;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-15) {
        if (std::abs(o[a]) > h[a]) return kInf;
        continue;
      }
      double ta = (-h[a] - o[a]) / d[a], tb = (h[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    return t0 <= t1 && t1 > 0 ? t0 : kInf;  // t0 may be negative: the ray starts inside
  }
  if (p.kind == Primitive::Kind::Ellipsoid) {
    const Eigen::Vector3d os = o.cwiseQuotient(h), ds = d.cwiseQuotient(h);
    const double a = ds.squaredNorm(), b = os.dot(ds), c = os.squaredNorm() - 1.0, disc = b * b - a * c;
    return disc < 0 ? kInf : (-b - std::sqrt(disc)) / a;
  }
  // Cylinder along z, radius h.x, half height h.z.
  double best = kInf;
  const double a = d.x() * d.x() + d.y() * d.y(), b = o.x() * d.x() + o.y() * d.y();
  const double c = o.x() * o.x() + o.y() * o.y() - h.x() * h.x(), disc = b * b - a * c;
  if (a > 0 && disc >= 0) {
    const double t = (-b - std::sqrt(disc)) / a;
    if (std::abs(o.z() + t * d.z()) <= h.z()) best = t;
  }
  for (double zc : {-h.z(), h.z()}) {
    if (std::abs(d.z()) < 1e-15) break;
    const double t = (zc - o.z()) / d.z();
    const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
    if (x * x + y * y <= h.x() * h.x()) best = std::min(best, t);
  }
  return best;
}

struct OracleHit {
  int object = -2;  // -2 = sky, -1 = static world or ground
  double z = 0.0;   // camera-frame depth
  bool ambiguous = false;
};

// Nearest surface along the ray through image point (u, v); q = K^-1 [u v 1] has z = 1, so the
// ray parameter along q is the camera-frame depth.
OracleHit cast(const RenderCamera& cam, const WorldSnapshot& w, double u, double v, double near = 0.1) {
  const Eigen::Vector3d q = cam.intrinsic.inverse() * Eigen::Vector3d(u, v, 1.0);
  const Eigen::Vector3d dir = cam.cam2global.linear() * q, origin = cam.cam2global.translation();
  OracleHit best;
  double best_z = kInf, second_z = kInf;
  auto consider = [&](double z, int object) {
    if (!(z >= near) || !std::isfinite(z)) return;
    if (z < best_z) {
      second_z = best_z;
      best_z = z;
      best.object = object;
    } else {
      second_z = std::min(second_z, z);
    }
  };
  if (std::abs(dir.z()) > 1e-12) consider((w.ground_z - origin.z()) / dir.z(), -1);
  for (const Primitive& p : w.primitives) {
    const Transform inv = p.pose.inverse();
    consider(ray_local(p, inv * origin, inv.linear() * dir), p.object);
  }
  if (best_z > 2000.0) return OracleHit{};  // the renderer's far limit of the ground
  best.z = best_z;
  best.ambiguous = second_z - best_z < 1e-3 * best_z;
  return best;
}

// Counts pixels whose rendered id differs from the oracle, skipping pixels whose oracle changes
// within 0.02 px of the centre (the renderer snaps vertices to 1/256 px).
struct Comparison {
  int mismatches = 0, ambiguous = 0, covered = 0;
};
Comparison compare(const RenderCamera& cam, const WorldSnapshot& w, const RenderedView& view, double near = 0.1) {
  Comparison c;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const OracleHit h = cast(cam, w, x + 0.5, y + 0.5, near);
      bool ambiguous = h.ambiguous;
      for (auto [dx, dy] : {std::pair{0.02, 0.0}, {-0.02, 0.0}, {0.0, 0.02}, {0.0, -0.02}})
        ambiguous = ambiguous || cast(cam, w, x + 0.5 + dx, y + 0.5 + dy, near).object != h.object;
      if (ambiguous) {
        ++c.ambiguous;
        continue;
      }
      const int expected_id = h.object >= 0 ? h.object : -1;
      const bool expect_sky = h.object == -2;
      if (view.object(y, x) != expected_id || (view.depth(y, x) == 0.0f) != expect_sky) ++c.mismatches;
      if (h.object >= 0) ++c.covered;
    }
  return c;
}

TEST(CameraView, SingleCuboidMatchesRayOracleExactly) {
  const RenderCamera cam = test_camera();
  WorldSnapshot w;
  w.ground_z = 0.0;
  w.primitives.push_back(box({12, 1.0, 0.8}, {2.3, 0.95, 0.8}, 0.6, 0));
  const RenderedView view = render_view(cam, w, 1);
  const Comparison c = compare(cam, w, view);
  EXPECT_EQ(c.mismatches, 0);
  EXPECT_LT(c.ambiguous, 60);  // only the silhouette boundary can be ambiguous
  EXPECT_GT(c.covered, 300);
  EXPECT_EQ(view.visible_pixels[0], view.unoccluded_pixels[0]);
  EXPECT_EQ(view.visible_pixels[0], cv::countNonZero(view.object == 0));
  // Visible box is the tight box of the id image.
  cv::Mat1b m(view.object == 0);
  std::vector<cv::Point> pts;
  cv::findNonZero(m, pts);
  EXPECT_EQ(view.visible_box[0], cv::boundingRect(pts));
}

TEST(CameraView, RandomScenesMatchRayOracle) {
  // Brute-force oracle over random overlapping, interpenetrating cuboids of several agents and
  // the static world, including boxes that reach behind the camera (near-plane clipping).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const RenderCamera cam = test_camera(96, 54);
  for (int scene = 0; scene < 12; ++scene) {
    WorldSnapshot w;
    w.ground_z = 0.0;
    for (int i = 0; i < 10; ++i) {
      const Eigen::Vector3d c(-3.0 + 30.0 * U(rng), -8.0 + 16.0 * U(rng), 3.0 * U(rng));
      const Eigen::Vector3d h(0.2 + 3.0 * U(rng), 0.2 + 2.0 * U(rng), 0.2 + 1.5 * U(rng));
      w.primitives.push_back(box(c, h, 6.28 * U(rng), static_cast<int>(i % 5) - 1));
    }
    const RenderedView view = render_view(cam, w, 4);
    const Comparison c = compare(cam, w, view);
    EXPECT_EQ(c.mismatches, 0) << "scene " << scene;
    // Masks do not depend on whether the appearance is rendered too.
    RenderOptions lean;
    lean.appearance = false;
    const RenderedView ids_only = render_view(cam, w, 4, lean);
    EXPECT_EQ(cv::countNonZero(view.object != ids_only.object), 0);
    EXPECT_EQ(cv::countNonZero(view.depth != ids_only.depth), 0);
    EXPECT_EQ(view.unoccluded_pixels, ids_only.unoccluded_pixels);
    EXPECT_LT(c.ambiguous, cam.width * cam.height / 8) << "scene " << scene;
  }
}

TEST(CameraView, CurvedPrimitivesCloseToExactSilhouette) {
  const RenderCamera cam = test_camera();
  WorldSnapshot w;
  w.ground_z = -100.0;
  Primitive cyl = box({10, -1.5, 1.5}, {0.8, 0.8, 1.2}, 0.3, 0);
  cyl.kind = Primitive::Kind::Cylinder;
  Primitive ell = box({14, 2.5, 1.8}, {1.5, 0.7, 0.9}, 1.0, 1);
  ell.kind = Primitive::Kind::Ellipsoid;
  w.primitives = {cyl, ell};
  const RenderedView view = render_view(cam, w, 2);
  for (int id = 0; id < 2; ++id) {
    int exact = 0, agree = 0;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const bool in = cast(cam, w, x + 0.5, y + 0.5).object == id;
        exact += in;
        agree += in && view.object(y, x) == id;
      }
    ASSERT_GT(exact, 200);
    SCOPED_TRACE(id);
    // Area-preserving tessellation: within 2% in area, and overlapping over 97%.
    EXPECT_NEAR(static_cast<double>(view.visible_pixels[id]) / exact, 1.0, 0.02);
    EXPECT_GT(static_cast<double>(agree) / exact, 0.97);
  }
}

TEST(CameraView, DepthOfFrontalWallIsItsDistance) {
  const RenderCamera cam = test_camera();
  WorldSnapshot w;
  w.ground_z = 0.0;
  w.primitives.push_back(box({15.0 + 0.5, 0, 3}, {0.5, 40, 10}, 0.0, -1));  // front face at x = 15 m
  const RenderedView view = render_view(cam, w, 0);
  int checked = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      if (view.depth(y, x) <= 0.0f) continue;
      const OracleHit h = cast(cam, w, x + 0.5, y + 0.5);
      EXPECT_NEAR(view.depth(y, x), h.z, 1e-4 * h.z) << x << "," << y;
      ++checked;
      if (h.object == -1 && view.is_static_structure(x, y)) {
        EXPECT_NEAR(view.depth(y, x), 15.0, 1e-3);
      }
    }
  EXPECT_EQ(checked, cam.width * cam.height);  // the wall and ground fill the image
  // Rows whose rays meet the ground before the wall show the ground, the rest the wall at 15 m.
  EXPECT_TRUE(view.is_static_structure(80, 10));
  EXPECT_FALSE(view.is_static_structure(80, 85));
  EXPECT_FLOAT_EQ(view.depth(10, 80), 15.0f);
}

TEST(CameraView, TiltedWallAndGroundDepth) {
  const RenderCamera cam = test_camera();
  WorldSnapshot w;
  w.ground_z = -0.3;
  w.primitives.push_back(box({20, 6, 2}, {0.2, 12, 4}, 0.7, -1));
  const RenderedView view = render_view(cam, w, 0);
  double worst = 0.0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const OracleHit h = cast(cam, w, x + 0.5, y + 0.5);
      if (h.object == -2) {
        EXPECT_EQ(view.depth(y, x), 0.0f);
        continue;
      }
      bool ambiguous = h.ambiguous;
      for (auto [dx, dy] : {std::pair{0.02, 0.0}, {-0.02, 0.0}, {0.0, 0.02}, {0.0, -0.02}})
        ambiguous = ambiguous || cast(cam, w, x + 0.5 + dx, y + 0.5 + dy).object != h.object;
      if (ambiguous) continue;
      worst = std::max(worst, std::abs(view.depth(y, x) - h.z) / h.z);
    }
  EXPECT_LT(worst, 1e-4);  // 1/z interpolated in float
  // Ground depth from the analytic coefficients: camera 1.8 m above the ground.
  const double inv = view.ground_inverse_depth[0] * 80.5 + view.ground_inverse_depth[1] * 80.5 + view.ground_inverse_depth[2];
  EXPECT_NEAR(1.0 / inv, 1.8 * 126.6 / (80.5 - 45.0), 1e-9);
}

TEST(CameraView, OccluderReducesVisibleButNotUnoccludedPixels) {
  const RenderCamera cam = test_camera();
  WorldSnapshot far_only, near_only, both;
  far_only.primitives = {box({20, 0, 1}, {2.2, 1.0, 0.8}, 0.2, 0)};
  near_only.primitives = {box({8, 0.6, 0.9}, {0.3, 0.3, 0.9}, 0.0, 1)};
  both.primitives = {far_only.primitives[0], near_only.primitives[0]};
  const RenderedView a = render_view(cam, far_only, 2), b = render_view(cam, near_only, 2), ab = render_view(cam, both, 2);
  ASSERT_GT(a.visible_pixels[0], 0);
  ASSERT_GT(b.visible_pixels[1], 0);
  EXPECT_EQ(ab.unoccluded_pixels[0], a.visible_pixels[0]);
  EXPECT_EQ(ab.unoccluded_pixels[1], b.visible_pixels[1]);
  EXPECT_EQ(ab.visible_pixels[1], b.visible_pixels[1]);
  // The far object loses exactly the pixels the near one covers.
  const int overlap = cv::countNonZero((a.object == 0) & (b.object == 1));
  ASSERT_GT(overlap, 20);
  EXPECT_EQ(ab.visible_pixels[0], a.visible_pixels[0] - overlap);
  EXPECT_LT(ab.visible_pixels[0], ab.unoccluded_pixels[0]);
  // A static wall in front hides it too, without changing its unoccluded count.
  both.primitives.push_back(box({12, -1.2, 1}, {0.1, 0.6, 2}, 0.0, -1));
  const RenderedView abw = render_view(cam, both, 2);
  EXPECT_LT(abw.visible_pixels[0], ab.visible_pixels[0]);
  EXPECT_EQ(abw.unoccluded_pixels[0], a.visible_pixels[0]);
}

TEST(CameraView, PartsBelowGroundAreHiddenAndNotCounted) {
  const RenderCamera cam = test_camera();
  WorldSnapshot w;
  w.primitives = {box({10, 0, 0.0}, {1.0, 1.0, 0.5}, 0.0, 0)};  // half of it under z = 0
  const RenderedView v = render_view(cam, w, 1);
  EXPECT_EQ(v.visible_pixels[0], v.unoccluded_pixels[0]);
  EXPECT_EQ(compare(cam, w, v).mismatches, 0);
}

TEST(CameraView, ObjectBehindCameraAndBadIds) {
  const RenderCamera cam = test_camera();
  WorldSnapshot w;
  w.primitives = {box({-10, 0, 1}, {1, 1, 1}, 0.0, 0)};
  const RenderedView v = render_view(cam, w, 1);
  EXPECT_EQ(v.visible_pixels[0], 0);
  EXPECT_EQ(v.unoccluded_pixels[0], 0);
  EXPECT_TRUE(v.visible_box[0].empty());
  w.primitives[0].object = 3;
  EXPECT_THROW(render_view(cam, w, 1), std::invalid_argument);
}

TEST(CameraView, MasksModeGivesTheSameIdsAndDepth) {
  const RenderCamera cam = test_camera();
  WorldSnapshot w;
  w.primitives = {box({12, 1.0, 0.8}, {2.3, 0.95, 0.8}, 0.6, 0), box({25, -4, 5}, {2, 6, 5}, 0.1, -1)};
  RenderOptions masks_only;
  masks_only.appearance = false;
  const RenderedView full = render_view(cam, w, 1), lean = render_view(cam, w, 1, masks_only);
  EXPECT_EQ(cv::countNonZero(full.object != lean.object), 0);
  EXPECT_EQ(cv::countNonZero(full.depth != lean.depth), 0);
  EXPECT_TRUE(lean.color.empty());
  EXPECT_EQ(full.color.size(), cv::Size(160, 90));
  RenderedView reused;
  render_view_into(cam, w, 1, masks_only, reused);
  const int* before = reused.object.ptr<int>(0);
  render_view_into(cam, w, 1, masks_only, reused);
  EXPECT_EQ(before, reused.object.ptr<int>(0));  // buffers reused
}

}  // namespace
}  // namespace sot::synth
