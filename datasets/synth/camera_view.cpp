// Camera renderer: every primitive is tessellated (cuboids exactly, cylinders and ellipsoids as
// area-preserving polyhedra), back faces are culled, triangles are clipped in 3D against the near
// plane and a guard band, snapped to 1/256 px and filled with exact integer edge functions (top-left
// rule: shared edges leave no gaps and no double coverage) against a z-buffer that starts as the
// ground plane. Agents also fill a private coverage bitmap, which gives the pixels they would
// cover without occluders.
#include "datasets/synth/camera_view.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sot::synth {

namespace {

constexpr int kSubBits = 8;  // sub-pixel precision of the snapped vertices
constexpr std::int64_t kSub = std::int64_t{1} << kSubBits;
constexpr std::int64_t kHalf = kSub / 2;  // pixel centres lie at half-pixel positions
constexpr double kGuard = 1024.0;         // guard band around the image for 3D clipping [px]
constexpr float kMaxGroundDepth = 2000.0f;  // ground farther than this is drawn as sky [m]
constexpr int kBandRows = 16;  // rows rendered together (16 x 1600 px x 8 bytes = 200 kB, fits L2)

// ---------------------------------------------------------------------------------------------
// Unit meshes, outward-oriented (counter-clockwise seen from outside).

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

void orient_outward(Mesh& m) {
  // Every primitive is convex and centred at the origin: the normal must point away from it.
  for (auto& t : m.triangles) {
    const Eigen::Vector3d& a = m.vertices[t[0]];
    const Eigen::Vector3d& b = m.vertices[t[1]];
    const Eigen::Vector3d& c = m.vertices[t[2]];
    if ((b - a).cross(c - a).dot(a + b + c) < 0.0) std::swap(t[1], t[2]);
  }
}

Mesh cuboid_mesh() {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1 ? 1.0 : -1.0, i & 2 ? 1.0 : -1.0, i & 4 ? 1.0 : -1.0);
  // Faces as quads of corner indices (bit 0 = x, bit 1 = y, bit 2 = z).
  const int quads[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  orient_outward(m);
  return m;
}

// Radius of the n-gon with the area of the unit circle.
double equal_area_radius(int n) {
  const double pi = 3.14159265358979323846;
  return std::sqrt(2.0 * pi / (n * std::sin(2.0 * pi / n)));
}

Mesh cylinder_mesh(int n) {
  Mesh m;
  const double r = equal_area_radius(n), pi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * pi * i / n;
    m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), -1.0);
    m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), 1.0);
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({2 * i, 2 * j, 2 * j + 1});
    m.triangles.push_back({2 * i, 2 * j + 1, 2 * i + 1});
  }
  for (int i = 1; i + 1 < n; ++i) {
    m.triangles.push_back({0, 2 * i, 2 * (i + 1)});
    m.triangles.push_back({1, 2 * i + 1, 2 * (i + 1) + 1});
  }
  orient_outward(m);
  return m;
}

Mesh ellipsoid_mesh(int n) {
  Mesh m;
  const int rings = n / 2;
  const double pi = 3.14159265358979323846;
  const double r = equal_area_radius(n);  // widen so the silhouette keeps the sphere's area
  m.vertices.emplace_back(0.0, 0.0, -1.0);
  for (int k = 1; k < rings; ++k) {
    const double polar = pi * k / rings, z = -std::cos(polar), s = std::sin(polar) * r;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * pi * i / n;
      m.vertices.emplace_back(s * std::cos(a), s * std::sin(a), z);
    }
  }
  m.vertices.emplace_back(0.0, 0.0, 1.0);
  const int top = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [n](int k, int i) { return 1 + (k - 1) * n + (i % n); };
  for (int i = 0; i < n; ++i) {
    m.triangles.push_back({0, ring(1, i), ring(1, i + 1)});
    m.triangles.push_back({top, ring(rings - 1, i), ring(rings - 1, i + 1)});
    for (int k = 1; k + 1 < rings; ++k) {
      m.triangles.push_back({ring(k, i), ring(k, i + 1), ring(k + 1, i + 1)});
      m.triangles.push_back({ring(k, i), ring(k + 1, i + 1), ring(k + 1, i)});
    }
  }
  orient_outward(m);
  return m;
}

// Curved primitives get more segments the larger they appear.
const Mesh& unit_mesh(Primitive::Kind kind, double radius_px) {
  static const Mesh cuboid = cuboid_mesh();
  // 16 segments keep the silhouette width within 1.3% of the true one, 32 within 0.4%.
  static const Mesh cylinders[2] = {cylinder_mesh(16), cylinder_mesh(32)};
  static const Mesh ellipsoids[2] = {ellipsoid_mesh(16), ellipsoid_mesh(32)};
  const int level = radius_px < 60.0 ? 0 : 1;
  switch (kind) {
    case Primitive::Kind::Cylinder: return cylinders[level];
    case Primitive::Kind::Ellipsoid: return ellipsoids[level];
    case Primitive::Kind::Cuboid: break;
  }
  return cuboid;
}

// ---------------------------------------------------------------------------------------------
// Integer helpers.

std::int64_t floor_div(std::int64_t a, std::int64_t b) {  // b > 0
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}
std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return -floor_div(-a, b); }

// ---------------------------------------------------------------------------------------------

/// A half-space n . p + d >= 0 in the camera frame.
struct Plane {
  Eigen::Vector3d n;
  double d = 0.0;
  double eval(const Eigen::Vector3d& p) const { return n.dot(p) + d; }
};

/// A projected triangle ready for filling.
struct ScreenTriangle {
  std::int64_t x[3], y[3];  ///< snapped vertices [1/256 px], positive orientation
  float inv_z[3];           ///< 1/z = inv_z[0] * u + inv_z[1] * v + inv_z[2] at pixel centre (u, v)
  std::uint8_t shade = 255;
  std::uint8_t color[3] = {0, 0, 0};
  std::int32_t object = -1;
  // Set up once by prepare(): edge i -> i+1 is E(X, Y) = A X + B Y + C >= 0 inside (top-left rule
  // folded into C), and the pixels the triangle's bounding box covers in the image.
  std::int64_t A[3], B[3], C[3];
  int x0, x1, y0, y1;  // inclusive pixel range
};

struct Target {
  int width = 0, height = 0;
  float* inv_depth = nullptr;  ///< the z-buffer holds 1/z (0 = sky), turned into depth at the end
  std::int32_t* object = nullptr;
  std::uint8_t* shade = nullptr;
  cv::Vec3b* color = nullptr;
  // Ground 1/z at pixel (x, y) = ground_row[y] + ground_dx * x, 0 where <= 1 / kMaxGroundDepth
  // (computed exactly as the first fill of the z-buffer, so both agree to the bit).
  const float* ground_row = nullptr;
  float ground_dx = 0.0f;
  // Coverage bitmap of the agent being drawn (its region of the image).
  std::uint8_t* coverage = nullptr;
  int cov_x0 = 0, cov_y0 = 0, cov_stride = 0;
};

struct PixelRange {
  int x0, x1, y0, y1;  // inclusive
  bool empty() const { return x0 > x1 || y0 > y1; }
};

/// Edge functions and pixel range; false when the triangle covers no pixel centre's box.
bool prepare(ScreenTriangle& t, int width, int height) {
  const std::int64_t xmin = std::min({t.x[0], t.x[1], t.x[2]}), xmax = std::max({t.x[0], t.x[1], t.x[2]});
  const std::int64_t ymin = std::min({t.y[0], t.y[1], t.y[2]}), ymax = std::max({t.y[0], t.y[1], t.y[2]});
  t.x0 = static_cast<int>(std::max<std::int64_t>(0, ceil_div(xmin - kHalf, kSub)));
  t.x1 = static_cast<int>(std::min<std::int64_t>(width - 1, floor_div(xmax - kHalf, kSub)));
  t.y0 = static_cast<int>(std::max<std::int64_t>(0, ceil_div(ymin - kHalf, kSub)));
  t.y1 = static_cast<int>(std::min<std::int64_t>(height - 1, floor_div(ymax - kHalf, kSub)));
  if (t.x0 > t.x1 || t.y0 > t.y1) return false;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const std::int64_t dx = t.x[j] - t.x[i], dy = t.y[j] - t.y[i];
    t.A[i] = -dy;
    t.B[i] = dx;
    t.C[i] = dy * t.x[i] - dx * t.y[i];
    const bool owns_ties = dy < 0 || (dy == 0 && dx > 0);  // exactly one of two triangles sharing an edge
    if (!owns_ties) t.C[i] -= 1;
  }
  return true;
}

/// Columns [lo, hi] of row py whose pixel centres the triangle covers (lo > hi: none).
inline void row_span(const ScreenTriangle& t, int py, int& lo_out, int& hi_out) {
  const std::int64_t Y = py * kSub + kHalf;
  std::int64_t lo = t.x0, hi = t.x1;
  for (int i = 0; i < 3; ++i) {
    const std::int64_t K = t.B[i] * Y + t.C[i];
    if (t.A[i] > 0) {
      lo = std::max(lo, ceil_div(-K - kHalf * t.A[i], kSub * t.A[i]));
    } else if (t.A[i] < 0) {
      hi = std::min(hi, floor_div(K + kHalf * t.A[i], -kSub * t.A[i]));
    } else if (K < 0) {
      hi = lo - 1;
    }
  }
  lo_out = static_cast<int>(lo);
  hi_out = static_cast<int>(hi);
}

// Ground 1/z at column x of a row (0 = sky or farther than kMaxGroundDepth).
inline float ground_inverse_depth_at(float row, float dx, int x) {
  const float inv = row + dx * static_cast<float>(x);
  return inv > 1.0f / kMaxGroundDepth ? inv : 0.0f;
}

/// Z-buffered fill of rows [row0, row1] of the triangle.
template <bool kAppearance>
void fill(const ScreenTriangle& t, Target& tg, int row0, int row1) {
  const float au = t.inv_z[0];
  const std::int32_t object = t.object;
  for (int py = std::max(t.y0, row0); py <= std::min(t.y1, row1); ++py) {
    int x0, x1;
    row_span(t, py, x0, x1);
    if (x0 > x1) continue;
    const float vc = static_cast<float>(py) + 0.5f;
    const float w_row = t.inv_z[1] * vc + t.inv_z[2] + 0.5f * au;
    float* inv_depth = tg.inv_depth + static_cast<std::ptrdiff_t>(py) * tg.width;
    std::int32_t* ids = tg.object + static_cast<std::ptrdiff_t>(py) * tg.width;
    int px = x0;
#if defined(__SSE2__)
    {  // four pixels at a time; the appearance is written only for the pixels that won
      const __m128 vau = _mm_set1_ps(au), vrow = _mm_set1_ps(w_row), four = _mm_set1_ps(4.0f);
      const __m128i vobj = _mm_set1_epi32(object);
      __m128 vpx = _mm_setr_ps(static_cast<float>(px), static_cast<float>(px + 1), static_cast<float>(px + 2),
                               static_cast<float>(px + 3));
      for (; px + 3 <= x1; px += 4) {
        const __m128 w = _mm_add_ps(vrow, _mm_mul_ps(vau, vpx));
        const __m128 d = _mm_loadu_ps(inv_depth + px);
        const __m128 nearer = _mm_cmpgt_ps(w, d);
        _mm_storeu_ps(inv_depth + px, _mm_or_ps(_mm_and_ps(nearer, w), _mm_andnot_ps(nearer, d)));
        const __m128i m = _mm_castps_si128(nearer);
        __m128i* id4 = reinterpret_cast<__m128i*>(ids + px);
        _mm_storeu_si128(id4, _mm_or_si128(_mm_and_si128(m, vobj), _mm_andnot_si128(m, _mm_loadu_si128(id4))));
        vpx = _mm_add_ps(vpx, four);
        if constexpr (kAppearance) {
          const int won = _mm_movemask_ps(nearer);
          for (int k = 0; k < 4; ++k) {
            if (!((won >> k) & 1)) continue;
            tg.shade[static_cast<std::ptrdiff_t>(py) * tg.width + px + k] = t.shade;
            tg.color[static_cast<std::ptrdiff_t>(py) * tg.width + px + k] = cv::Vec3b(t.color[0], t.color[1], t.color[2]);
          }
        }
      }
    }
#endif
    for (; px <= x1; ++px) {
      const float w = w_row + au * static_cast<float>(px);
      const float d = inv_depth[px];
      const bool nearer = w > d;  // larger 1/z = nearer; the sky holds 0
      inv_depth[px] = nearer ? w : d;
      ids[px] = nearer ? object : ids[px];
      if constexpr (kAppearance) {
        if (nearer) {
          tg.shade[static_cast<std::ptrdiff_t>(py) * tg.width + px] = t.shade;
          tg.color[static_cast<std::ptrdiff_t>(py) * tg.width + px] = cv::Vec3b(t.color[0], t.color[1], t.color[2]);
        }
      }
    }
  }
}

/// Pixels the triangle covers above the ground, into the coverage bitmap (no z-buffer: the pixels
/// an agent would cover without occluders).
void cover(const ScreenTriangle& t, Target& tg) {
  const float au = t.inv_z[0];
  for (int py = t.y0; py <= t.y1; ++py) {
    int x0, x1;
    row_span(t, py, x0, x1);
    if (x0 > x1) continue;
    const float w_row = t.inv_z[1] * (static_cast<float>(py) + 0.5f) + t.inv_z[2] + 0.5f * au;
    const float g_row = tg.ground_row[py];
    std::uint8_t* cov = tg.coverage + static_cast<std::ptrdiff_t>(py - tg.cov_y0) * tg.cov_stride - tg.cov_x0;
    for (int px = x0; px <= x1; ++px) {
      const float w = w_row + au * static_cast<float>(px);
      cov[px] |= static_cast<std::uint8_t>(w > ground_inverse_depth_at(g_row, tg.ground_dx, px));
    }
  }
}

/// Turns one primitive into screen triangles (appended to `out`).
class Tessellator {
 public:
  Tessellator(const RenderCamera& camera, const RenderOptions& options) : camera_(camera) {
    const Eigen::Matrix3d& K = camera.intrinsic;
    if (std::abs(K(2, 0)) > 1e-12 || std::abs(K(2, 1)) > 1e-12 || std::abs(K(2, 2) - 1.0) > 1e-12)
      throw std::invalid_argument("render_view: the intrinsic matrix must have the last row [0 0 1]");
    k_inv_ = K.inverse();
    global2cam_ = camera.cam2global.inverse();
    cam_rotation_ = camera.cam2global.rotation();
    const Eigen::Vector3d k0 = K.row(0).transpose(), k1 = K.row(1).transpose();
    const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
    const double W = camera.width, H = camera.height;
    // Clipping: near plane and the guard band; culling: near plane and the image frustum.
    clip_ = {Plane{ez, -options.near_plane}, Plane{k0 + kGuard * ez, 0.0}, Plane{(W + kGuard) * ez - k0, 0.0},
             Plane{k1 + kGuard * ez, 0.0}, Plane{(H + kGuard) * ez - k1, 0.0}};
    cull_ = {Plane{ez, -options.near_plane}, Plane{k0, 0.0}, Plane{W * ez - k0, 0.0}, Plane{k1, 0.0}, Plane{H * ez - k1, 0.0}};
    for (Plane& p : cull_) {
      const double norm = p.n.norm();
      p.n /= norm;
      p.d /= norm;
    }
    sun_ = Eigen::Vector3d(0.35, 0.25, 0.9).normalized();
  }

  /// False when the primitive lies wholly outside the view.
  bool tessellate(const Primitive& p, std::vector<ScreenTriangle>& out) {
    const Transform prim2cam = global2cam_ * p.pose;
    const Eigen::Vector3d centre = prim2cam.translation();
    Eigen::Vector3d scale = p.half_extents;
    if (p.kind == Primitive::Kind::Cylinder) scale.y() = scale.x();
    const double radius = p.kind == Primitive::Kind::Cuboid ? scale.norm()
                          : p.kind == Primitive::Kind::Cylinder
                              ? std::hypot(scale.x() * equal_area_radius(16), scale.z())
                              : scale.maxCoeff() * equal_area_radius(16);
    for (const Plane& pl : cull_)
      if (pl.eval(centre) < -radius) return false;
    const double radius_px = camera_.intrinsic(0, 0) * scale.head<2>().maxCoeff() / std::max(centre.z(), 0.5);
    const Mesh& mesh = unit_mesh(p.kind, radius_px);
    const Eigen::Matrix3d A = prim2cam.linear() * scale.asDiagonal();
    cam_.resize(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) cam_[i] = A * mesh.vertices[i] + centre;
    const float shade_scale = 0.75f + 0.25f * std::clamp(p.reflectivity, 0.0f, 1.0f);
    for (const auto& tri : mesh.triangles) {
      const Eigen::Vector3d &a = cam_[tri[0]], &b = cam_[tri[1]], &c = cam_[tri[2]];
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const double plane_d = n.dot(a);
      if (plane_d >= 0.0) continue;  // back face or edge-on (camera at the origin)
      ScreenTriangle st;
      // 1/z over the image: the triangle's plane n . p = plane_d met by the pixel ray K^-1 [u v 1].
      for (int k = 0; k < 3; ++k) st.inv_z[k] = static_cast<float>(n.dot(k_inv_.col(k)) / plane_d);
      const double lambert = std::max(0.0, (cam_rotation_ * n).normalized().dot(sun_));
      st.shade = static_cast<std::uint8_t>(std::lround(255.0 * shade_scale * (0.35 + 0.65 * lambert)));
      std::copy(p.color, p.color + 3, st.color);
      emit(a, b, c, st, out);
    }
    return true;
  }

 private:
  void emit(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, ScreenTriangle st,
            std::vector<ScreenTriangle>& out) {
    poly_ = {a, b, c};
    bool inside = true;
    for (const Plane& pl : clip_)
      inside = inside && pl.eval(a) >= 0.0 && pl.eval(b) >= 0.0 && pl.eval(c) >= 0.0;
    if (!inside) {
      for (const Plane& pl : clip_) {
        clip(pl);
        if (poly_.size() < 3) return;
      }
    }
    // Project and snap, then fan-triangulate the (convex) clipped polygon.
    snapped_.clear();
    for (const Eigen::Vector3d& p : poly_) {
      const Eigen::Vector3d q = camera_.intrinsic * p;
      snapped_.push_back({std::llround(q.x() / q.z() * kSub), std::llround(q.y() / q.z() * kSub)});
    }
    for (std::size_t i = 1; i + 1 < snapped_.size(); ++i) {
      const auto &p0 = snapped_[0], &p1 = snapped_[i], &p2 = snapped_[i + 1];
      const std::int64_t area = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
      if (area == 0) continue;
      const auto& q1 = area > 0 ? p1 : p2;
      const auto& q2 = area > 0 ? p2 : p1;
      st.x[0] = p0[0], st.y[0] = p0[1], st.x[1] = q1[0], st.y[1] = q1[1], st.x[2] = q2[0], st.y[2] = q2[1];
      out.push_back(st);
    }
  }

  // Sutherland-Hodgman against one plane. The crossing point of an edge is computed from its
  // endpoints in a fixed order, so the two triangles sharing the edge get the same point.
  void clip(const Plane& pl) {
    next_.clear();
    const std::size_t n = poly_.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& cur = poly_[i];
      const Eigen::Vector3d& nxt = poly_[(i + 1) % n];
      const double dc = pl.eval(cur), dn = pl.eval(nxt);
      if (dc >= 0.0) next_.push_back(cur);
      if ((dc >= 0.0) != (dn >= 0.0)) {
        const bool ordered = std::lexicographical_compare(cur.data(), cur.data() + 3, nxt.data(), nxt.data() + 3);
        const Eigen::Vector3d& p = ordered ? cur : nxt;
        const Eigen::Vector3d& q = ordered ? nxt : cur;
        const double dp = ordered ? dc : dn, dq = ordered ? dn : dc;
        next_.push_back(p + (q - p) * (dp / (dp - dq)));
      }
    }
    std::swap(poly_, next_);
  }

  const RenderCamera& camera_;
  Eigen::Matrix3d k_inv_, cam_rotation_;
  Transform global2cam_;
  std::array<Plane, 5> clip_, cull_;
  Eigen::Vector3d sun_;
  std::vector<Eigen::Vector3d> cam_, poly_, next_;
  std::vector<std::array<std::int64_t, 2>> snapped_;
};

// Ground plane z = ground_z: inverse depth coefficients at pixel centres, and the first fill of
// the buffers (sky where the ray misses the ground).
std::array<double, 3> ground_coefficients(const RenderCamera& camera, double ground_z) {
  const Eigen::Vector3d n_cam = camera.cam2global.rotation().transpose() * Eigen::Vector3d::UnitZ();
  const double d = ground_z - camera.cam2global.translation().z();  // n_cam . p = d on the ground
  if (d >= 0.0) return {0.0, 0.0, 0.0};                             // camera at or below the ground
  const Eigen::Matrix3d k_inv = camera.intrinsic.inverse();
  return {n_cam.dot(k_inv.col(0)) / d, n_cam.dot(k_inv.col(1)) / d, n_cam.dot(k_inv.col(2)) / d};
}

std::vector<float> ground_rows(const std::array<double, 3>& g, int height) {
  std::vector<float> rows(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) rows[y] = static_cast<float>(g[1] * (y + 0.5) + g[2] + 0.5 * g[0]);
  return rows;
}

// floor() without a libm call (baseline x86-64 has no SSE4.1 round); |v| < 2^31.
inline int fast_floor(float v) {
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i));
}

/// First fill of rows [row0, row1]: the ground's 1/z (0 = sky), no agent, and the appearance.
void fill_ground_and_sky(const RenderCamera& camera, const std::vector<float>& rows, float g0, bool appearance, RenderedView& view,
                         int row0, int row1) {
  const Eigen::Matrix3d ray = camera.cam2global.rotation() * camera.intrinsic.inverse();  // pixel -> global direction
  const Eigen::Vector3d origin = camera.cam2global.translation();
  for (int y = row0; y <= row1; ++y) {
    const float row = rows[y];
    float* inv_depth = view.depth.ptr<float>(y);  // holds 1/z until render_view_into converts it
    for (int x = 0; x < camera.width; ++x) inv_depth[x] = ground_inverse_depth_at(row, g0, x);
    std::fill(view.object.ptr<std::int32_t>(y), view.object.ptr<std::int32_t>(y) + camera.width, -1);
    if (!appearance) continue;
    std::uint8_t* shade = view.shade.ptr<std::uint8_t>(y);
    cv::Vec3b* color = view.color.ptr<cv::Vec3b>(y);
    // Sky: pale near the horizon, deeper blue above.
    const double up = std::clamp(1.0 - static_cast<double>(y) / camera.height, 0.0, 1.0);
    const cv::Vec3b sky(static_cast<std::uint8_t>(235 - 20 * up), static_cast<std::uint8_t>(215 - 45 * up),
                        static_cast<std::uint8_t>(200 - 80 * up));
    // Ground point of pixel x: origin + (r0 + x * rx) / (1/z), in float (only the tile parity is used).
    const Eigen::Vector3d r0 = ray * Eigen::Vector3d(0.5, y + 0.5, 1.0), rx = ray.col(0);
    const float ox = static_cast<float>(origin.x() / 4.0), oy = static_cast<float>(origin.y() / 4.0);
    const float r0x = static_cast<float>(r0.x() / 4.0), r0y = static_cast<float>(r0.y() / 4.0);
    const float rxx = static_cast<float>(rx.x() / 4.0), rxy = static_cast<float>(rx.y() / 4.0);
    const cv::Vec3b asphalt(112, 116, 118);
    // 1/z of the ground is linear along the row, so its pixels form one run [g0x, g1x).
    int g0x = 0, g1x = camera.width;
    while (g0x < camera.width && inv_depth[g0x] == 0.0f) ++g0x;
    while (g1x > g0x && inv_depth[g1x - 1] == 0.0f) --g1x;
    std::fill(color, color + g0x, sky);
    std::fill(color + g0x, color + g1x, asphalt);
    std::fill(color + g1x, color + camera.width, sky);
    std::fill(shade, shade + g0x, std::uint8_t{255});
    std::fill(shade + g1x, shade + camera.width, std::uint8_t{255});
    // Asphalt in 4 m tiles of slightly different brightness, so distance and motion read well.
    for (int x = g0x; x < g1x; ++x) {
      const float z = 1.0f / inv_depth[x], fx = static_cast<float>(x);
      const int tile = fast_floor(ox + (r0x + fx * rxx) * z) + fast_floor(oy + (r0y + fx * rxy) * z);
      shade[x] = static_cast<std::uint8_t>(186 + 14 * (tile & 1));
    }
  }
}

// Visible pixels and tight box of an agent, looked for only where it was drawn.
void count_visible(RenderedView& view, int id, const PixelRange& drawn) {
  std::int64_t count = 0;
  int x0 = drawn.x1 + 1, x1 = -1, y0 = -1, y1 = -1;
  for (int y = drawn.y0; y <= drawn.y1; ++y) {
    const std::int32_t* row = view.object.ptr<std::int32_t>(y);
    int n = 0;
    for (int x = drawn.x0; x <= drawn.x1; ++x) n += row[x] == id;
    if (n == 0) continue;
    count += n;
    if (y0 < 0) y0 = y;
    y1 = y;
    int first = drawn.x0, last = drawn.x1;
    while (row[first] != id) ++first;
    while (row[last] != id) --last;
    x0 = std::min(x0, first);
    x1 = std::max(x1, last);
  }
  view.visible_pixels[id] = count;
  view.visible_box[id] = count > 0 ? cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) : cv::Rect();
}

// The z-buffer's 1/z -> camera-frame depth (0 stays 0: sky), rows [row0, row1].
void inverse_to_depth(cv::Mat1f& buffer, int row0, int row1) {
  for (int y = row0; y <= row1; ++y) {
    float* p = buffer.ptr<float>(y);
    int x = 0;
#if defined(__SSE2__)
    const __m128 one = _mm_set1_ps(1.0f), zero = _mm_setzero_ps();
    for (; x + 4 <= buffer.cols; x += 4) {
      const __m128 w = _mm_loadu_ps(p + x);
      const __m128 sky = _mm_cmple_ps(w, zero);
      const __m128 z = _mm_div_ps(one, _mm_or_ps(_mm_and_ps(sky, one), _mm_andnot_ps(sky, w)));
      _mm_storeu_ps(p + x, _mm_andnot_ps(sky, z));
    }
#endif
    for (; x < buffer.cols; ++x) p[x] = p[x] > 0.0f ? 1.0f / p[x] : 0.0f;
  }
}

}  // namespace

bool RenderedView::is_static_structure(int x, int y) const {
  const float d = depth(y, x);
  if (object(y, x) >= 0 || d <= 0.0f) return false;
  const double inv = ground_inverse_depth[0] * (x + 0.5) + ground_inverse_depth[1] * (y + 0.5) + ground_inverse_depth[2];
  return inv * kMaxGroundDepth <= 1.0 || static_cast<double>(d) * inv < 1.0 - 1e-4;
}

void render_view_into(const RenderCamera& camera, const WorldSnapshot& world, int num_objects, const RenderOptions& options,
                      RenderedView& view) {
  if (camera.width <= 0 || camera.height <= 0) throw std::invalid_argument("render_view: empty image size");
  if (num_objects < 0) throw std::invalid_argument("render_view: negative object count");
  for (std::size_t i = 0; i < world.primitives.size(); ++i) {
    const std::int32_t o = world.primitives[i].object;
    if (o < -1 || o >= num_objects)
      throw std::invalid_argument("render_view: primitive " + std::to_string(i) + " has object id " + std::to_string(o) +
                                  " outside -1.." + std::to_string(num_objects - 1));
  }
  const int W = camera.width, H = camera.height;
  view.object.create(H, W);
  view.depth.create(H, W);
  if (options.appearance) {
    view.shade.create(H, W);
    view.color.create(H, W);
  } else {
    view.shade.release();
    view.color.release();
  }
  view.ground_inverse_depth = ground_coefficients(camera, world.ground_z);
  const std::vector<float> ground_row = ground_rows(view.ground_inverse_depth, H);
  const float ground_dx = static_cast<float>(view.ground_inverse_depth[0]);

  Target tg;
  tg.width = W;
  tg.height = H;
  tg.inv_depth = view.depth.ptr<float>(0);
  tg.object = view.object.ptr<std::int32_t>(0);
  if (options.appearance) {
    tg.shade = view.shade.ptr<std::uint8_t>(0);
    tg.color = view.color.ptr<cv::Vec3b>(0);
  }
  tg.ground_row = ground_row.data();
  tg.ground_dx = ground_dx;

  // 1. Triangles of every agent (by id), then of the static world; the agents' coverage bitmaps.
  std::vector<std::vector<std::size_t>> by_object(static_cast<std::size_t>(num_objects) + 1);
  for (std::size_t i = 0; i < world.primitives.size(); ++i) {
    const std::int32_t o = world.primitives[i].object;
    by_object[o < 0 ? num_objects : o].push_back(i);
  }
  view.unoccluded_pixels.assign(num_objects, 0);
  std::vector<PixelRange> drawn(static_cast<std::size_t>(num_objects), PixelRange{0, -1, 0, -1});
  Tessellator tess(camera, options);
  std::vector<ScreenTriangle> tris;
  std::vector<std::uint8_t> coverage;
  for (int o = 0; o <= num_objects; ++o) {
    const std::size_t begin = tris.size();
    for (std::size_t i : by_object[o]) tess.tessellate(world.primitives[i], tris);
    std::size_t kept = begin;
    PixelRange box{W, -1, H, -1};
    for (std::size_t k = begin; k < tris.size(); ++k) {
      ScreenTriangle& t = tris[k];
      t.object = o < num_objects ? o : -1;
      if (!prepare(t, W, H)) continue;
      box = {std::min(box.x0, t.x0), std::max(box.x1, t.x1), std::min(box.y0, t.y0), std::max(box.y1, t.y1)};
      tris[kept++] = t;
    }
    tris.resize(kept);
    if (o == num_objects || box.empty()) continue;
    drawn[o] = box;
    tg.cov_x0 = box.x0;
    tg.cov_y0 = box.y0;
    tg.cov_stride = box.x1 - box.x0 + 1;
    coverage.assign(static_cast<std::size_t>(tg.cov_stride) * (box.y1 - box.y0 + 1), 0);
    tg.coverage = coverage.data();
    for (std::size_t k = begin; k < tris.size(); ++k) cover(tris[k], tg);
    std::int64_t covered = 0;
    for (std::uint8_t c : coverage) covered += c;
    view.unoccluded_pixels[o] = covered;
  }

  // 2. Bands of rows small enough to stay in the cache: each is initialised with the ground,
  // filled with the triangles that reach it (in the order above) and turned into depth.
  const int num_bands = (H + kBandRows - 1) / kBandRows;
  std::vector<std::vector<std::uint32_t>> band(static_cast<std::size_t>(num_bands));
  for (std::size_t k = 0; k < tris.size(); ++k)
    for (int b = tris[k].y0 / kBandRows; b <= tris[k].y1 / kBandRows; ++b) band[b].push_back(static_cast<std::uint32_t>(k));
  for (int b = 0; b < num_bands; ++b) {
    const int row0 = b * kBandRows, row1 = std::min(H, row0 + kBandRows) - 1;
    fill_ground_and_sky(camera, ground_row, ground_dx, options.appearance, view, row0, row1);
    for (std::uint32_t k : band[b]) {
      if (options.appearance) {
        fill<true>(tris[k], tg, row0, row1);
      } else {
        fill<false>(tris[k], tg, row0, row1);
      }
    }
    inverse_to_depth(view.depth, row0, row1);
  }

  // 3. What is left visible of each agent.
  view.visible_pixels.assign(num_objects, 0);
  view.visible_box.assign(num_objects, cv::Rect());
  for (int o = 0; o < num_objects; ++o)
    if (!drawn[o].empty()) count_visible(view, o, drawn[o]);
}

RenderedView render_view(const RenderCamera& camera, const WorldSnapshot& world, int num_objects, const RenderOptions& options) {
  RenderedView view;
  render_view_into(camera, world, num_objects, options, view);
  return view;
}

RenderedView render_view(const RenderCamera& camera, const WorldSnapshot& world, int num_objects) {
  return render_view(camera, world, num_objects, RenderOptions{});
}

}  // namespace sot::synth
