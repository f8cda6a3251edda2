// sotbench.Box, Dataset, Tracklets, Tracklet, Frame, Camera, FirstBox.
#include <cmath>

#include "datasets/nuscenes/protocol_data.hpp"
#include "src/app/dataset_options.hpp"
#include "src/core/error.hpp"
#include "src/python/bindings.hpp"

namespace sot::python {

const nuscenes::Dataset& DatasetHandle::get() const {
  if (!dataset) throw py::value_error("the Dataset is closed");
  return *dataset;
}

void FrameHolder::detach() {
  if (!view) return;
  owned = *view;
  view = nullptr;
}

py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

nlohmann::json to_json(const py::handle& value, const std::string& what) {
  std::string text;
  try {
    text = py::module_::import("json").attr("dumps")(value, py::arg("allow_nan") = false).cast<std::string>();
  } catch (py::error_already_set& e) {
    throw py::type_error(what + ": not JSON-serialisable (" + std::string(py::str(e.value())) + ")");
  }
  return nlohmann::json::parse(text);
}

std::string path_of(const py::handle& value, const std::string& what) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  const py::object os = py::module_::import("os");
  if (py::isinstance(value, os.attr("PathLike"))) return os.attr("fspath")(value).cast<std::string>();
  throw py::type_error(what + ": expected a path (str or os.PathLike), got " + std::string(py::str(py::type::of(value).attr("__name__"))));
}

py::array_t<double> xyz_array(const Eigen::Matrix3Xd& xyz) {
  py::array_t<double> a({static_cast<py::ssize_t>(xyz.cols()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < xyz.cols(); ++i)
    for (int k = 0; k < 3; ++k) m(i, k) = xyz(k, i);
  return a;
}

py::array_t<double> matrix_array(const Transform& t) {
  py::array_t<double> a({4, 4});
  auto m = a.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = t.matrix()(r, c);
  return a;
}

py::array read_only(py::array a) {
  a.attr("flags").attr("writeable") = false;
  return a;
}

Box make_box(const std::vector<double>& center, const std::vector<double>& wlh, std::optional<double> yaw,
             std::optional<std::vector<double>> rotation) {
  if (center.size() != 3) throw py::value_error("Box: center must have 3 numbers, got " + std::to_string(center.size()));
  if (wlh.size() != 3) throw py::value_error("Box: wlh must have 3 numbers, got " + std::to_string(wlh.size()));
  if (yaw.has_value() == rotation.has_value()) throw py::value_error("Box: give exactly one of yaw and rotation");
  Box b;
  b.center = Eigen::Vector3d(center[0], center[1], center[2]);
  b.wlh = Eigen::Vector3d(wlh[0], wlh[1], wlh[2]);
  if (yaw) {
    b.orientation = yaw_quaternion(*yaw);
  } else {
    if (rotation->size() != 4) throw py::value_error("Box: rotation must be 4 numbers [w, x, y, z]");
    try {
      b.orientation = box_rotation_wxyz({(*rotation)[0], (*rotation)[1], (*rotation)[2], (*rotation)[3]});
    } catch (const std::invalid_argument&) {
      throw py::value_error("Box: rotation is not a unit quaternion [w, x, y, z]");
    }
  }
  if (!b.is_valid()) throw py::value_error("Box: every number must be finite and every size > 0");
  return b;
}

namespace {

py::array_t<double> vec3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  auto m = a.mutable_unchecked<1>();
  for (int k = 0; k < 3; ++k) m(k) = v[k];
  return a;
}

py::array_t<double> wxyz_array(const Eigen::Quaterniond& q) {
  const auto w = to_wxyz(q);
  py::array_t<double> a(4);
  auto m = a.mutable_unchecked<1>();
  for (int k = 0; k < 4; ++k) m(k) = w[static_cast<std::size_t>(k)];
  return a;
}

std::string box_repr(const Box& b) {
  char text[256];
  std::snprintf(text, sizeof text, "Box(center=[%.3f, %.3f, %.3f], wlh=[%.3f, %.3f, %.3f], yaw=%.4f)", b.center.x(), b.center.y(),
                b.center.z(), b.wlh.x(), b.wlh.y(), b.wlh.z(), b.yaw());
  return text;
}

// The tracklets of one selection, with the dataset they index into.
struct TrackletsHolder {
  DatasetRef dataset;
  contracts::TrackletSet set;
  std::vector<std::string> categories;
};
using TrackletsRef = std::shared_ptr<TrackletsHolder>;

struct TrackletRef {
  TrackletsRef set;
  std::size_t index = 0;
  const contracts::Tracklet& get() const { return set->set.tracklets[index]; }
};

// One value per frame of a tracklet as an (N,) array.
template <class T, class F>
py::array_t<T> per_frame(const TrackletRef& t, F value) {
  const auto& fr = t.get().frames;
  py::array_t<T> a(static_cast<py::ssize_t>(fr.size()));
  auto v = a.template mutable_unchecked<1>();
  for (std::size_t i = 0; i < fr.size(); ++i) v(static_cast<py::ssize_t>(i)) = static_cast<T>(value(fr[i]));
  return a;
}

app::DatasetOptions selection_of(const std::string& split, const std::optional<std::vector<std::string>>& scenes,
                                 const std::optional<std::vector<std::string>>& categories) {
  app::DatasetOptions o;
  o.split = split;
  if (scenes) o.scenes = *scenes;
  if (categories) o.categories = *categories;
  o.source = "";  // errors name the keyword arguments as the command's options
  return o;
}

FrameRef frame_of(const DatasetRef& ds, std::size_t keyframe, bool points) {
  auto h = std::make_shared<FrameHolder>();
  {
    py::gil_scoped_release release;
    h->owned = ds->get().frame(keyframe, points);
  }
  h->dataset = ds;
  return h;
}

// A float32 copy of a 3 x N matrix as N x 3 rows, made once into `cache`.
const float* float32_rows(const Eigen::Matrix3Xd& xyz, std::vector<float>& cache, bool& made) {
  if (!made) {
    cache.resize(static_cast<std::size_t>(xyz.cols()) * 3);
    for (Eigen::Index i = 0; i < xyz.cols(); ++i)
      for (int k = 0; k < 3; ++k) cache[static_cast<std::size_t>(i) * 3 + static_cast<std::size_t>(k)] = static_cast<float>(xyz(k, i));
    made = true;
  }
  return cache.data();
}

const float* points32(FrameHolder& h) { return float32_rows(h.frame().points.xyz, h.points32, h.have_points32); }
const float* sensor32(FrameHolder& h) { return float32_rows(h.frame().sensor_points.xyz, h.sensor32, h.have_sensor32); }

}  // namespace

void bind_data(py::module_& m) {
  py::class_<Box>(m, "Box", "A 3D box in the nuScenes devkit convention: centre [m], size wlh = (width, length, height) [m] "
                            "with the length along the heading, rotation as a unit quaternion (w, x, y, z).")
      .def(py::init(&make_box), py::arg("center"), py::arg("wlh"), py::arg("yaw") = py::none(), py::arg("rotation") = py::none(),
           "Box(center, wlh, yaw=None, rotation=None): exactly one of yaw [rad, about +z] and rotation (w, x, y, z).")
      .def_property_readonly("center", [](const Box& b) { return vec3(b.center); }, "centre (3,) [m], a copy")
      .def_property_readonly("wlh", [](const Box& b) { return vec3(b.wlh); }, "width, length, height (3,) [m], a copy")
      .def_property_readonly("rotation", [](const Box& b) { return wxyz_array(b.orientation); }, "unit quaternion (w, x, y, z), a copy")
      .def_property_readonly("yaw", &Box::yaw, "heading about +z [rad], in (-pi, pi]")
      .def("as_array", [](const Box& b) {
             py::array_t<double> a(7);
             auto v = a.mutable_unchecked<1>();
             for (int k = 0; k < 3; ++k) v(k) = b.center[k], v(3 + k) = b.wlh[k];
             v(6) = b.yaw();
             return a;
           }, "(7,) array: x, y, z, w, l, h, yaw")
      .def("contains", [](const Box& b, const std::vector<double>& p, double factor) {
             if (p.size() != 3) throw py::value_error("contains: expected a point of 3 numbers");
             return b.contains(Eigen::Vector3d(p[0], p[1], p[2]), factor);
           }, py::arg("point"), py::arg("wlh_factor") = 1.0, "the devkit's points-in-box rule (boundaries inside)")
      .def("__eq__", [](const Box& a, const Box& b) {
             return a.center == b.center && a.wlh == b.wlh && a.orientation.coeffs() == b.orientation.coeffs();
           })
      .def("__repr__", &box_repr);

  py::class_<FirstBoxView>(m, "FirstBox", "What an in-process tracker's init() is given: the first (ground-truth) box of the "
                                          "tracklet, the only ground truth a tracker sees, with the tracklet's token and category.")
      .def_property_readonly("box", [](const FirstBoxView& f) { return f.first.box; })
      .def_property_readonly("tracklet", [](const FirstBoxView& f) { return f.first.tracklet.str(); }, "instance token")
      .def_property_readonly("category", [](const FirstBoxView& f) { return f.first.category; }, "Car, Pedestrian, ...")
      .def_property_readonly("sample", [](const FirstBoxView& f) { return f.first.sample.str(); }, "sample token of frame 0")
      .def_property_readonly("center", [](const FirstBoxView& f) { return vec3(f.first.box.center); })
      .def_property_readonly("wlh", [](const FirstBoxView& f) { return vec3(f.first.box.wlh); })
      .def_property_readonly("rotation", [](const FirstBoxView& f) { return wxyz_array(f.first.box.orientation); })
      .def_property_readonly("yaw", [](const FirstBoxView& f) { return f.first.box.yaw(); })
      .def("__repr__", [](const FirstBoxView& f) { return "FirstBox(" + f.first.category + ", " + box_repr(f.first.box) + ")"; });

  py::class_<contracts::CameraView>(m, "Camera", "One camera image of a keyframe, with what projecting into it needs.")
      .def_readonly("channel", &contracts::CameraView::channel)
      .def_property_readonly("sample_data", [](const contracts::CameraView& c) { return c.sample_data_token.str(); })
      .def_readonly("timestamp", &contracts::CameraView::timestamp, "[us]")
      .def_readonly("width", &contracts::CameraView::width)
      .def_readonly("height", &contracts::CameraView::height)
      .def_property_readonly("intrinsic", [](const contracts::CameraView& c) {
             py::array_t<double> a({3, 3});
             auto v = a.mutable_unchecked<2>();
             for (int r = 0; r < 3; ++r)
               for (int k = 0; k < 3; ++k) v(r, k) = c.intrinsic(r, k);
             return a;
           }, "3 x 3: pixels from camera coordinates")
      .def_property_readonly("sensor2ego", [](const contracts::CameraView& c) { return matrix_array(c.sensor2ego); }, "4 x 4")
      .def_property_readonly("ego2global", [](const contracts::CameraView& c) { return matrix_array(c.ego2global); }, "4 x 4, at the camera's timestamp")
      .def_property_readonly("camera2global", [](const contracts::CameraView& c) { return matrix_array(c.camera2global()); }, "4 x 4")
      .def_readonly("image_path", &contracts::CameraView::image_path)
      .def_readonly("mask_path", &contracts::CameraView::mask_path, "its instance-mask file (may not exist)")
      .def("__repr__", [](const contracts::CameraView& c) { return "Camera(" + c.channel + ")"; });

  py::class_<FrameHolder, FrameRef>(m, "Frame",
                                    "One keyframe as a tracker sees it (no ground truth): the LIDAR_TOP scan, raw points "
                                    "first and any virtual cues after them, and the six cameras. Its arrays are read-only "
                                    "and keep the Frame (not the Dataset) alive.")
      .def_property_readonly("sample_token", [](const FrameHolder& h) { return h.frame().sample_token.str(); })
      .def_property_readonly("lidar_token", [](const FrameHolder& h) { return h.frame().lidar_token.str(); })
      .def_property_readonly("timestamp", [](const FrameHolder& h) { return h.frame().timestamp; }, "LiDAR timestamp [us]")
      .def_property_readonly("lidar_path", [](const FrameHolder& h) { return h.frame().lidar_path; })
      .def_property_readonly("points", [](py::object self) {
             FrameHolder& h = self.cast<FrameHolder&>();
             const auto n = static_cast<py::ssize_t>(h.frame().points.size());
             return read_only(py::array_t<float>({n, py::ssize_t{3}}, points32(h), self));
           }, "float32 (N, 3): every point in the global frame [m], raw then cues (what the external protocol sends)")
      .def_property_readonly("points_f64", [](py::object self) {
             FrameHolder& h = self.cast<FrameHolder&>();
             const auto& xyz = h.frame().points.xyz;
             const auto n = static_cast<py::ssize_t>(xyz.cols());
             if (h.view) return read_only(xyz_array(xyz));  // the runner's memory: a copy
             return read_only(py::array_t<double>({n, py::ssize_t{3}}, {py::ssize_t{3 * sizeof(double)}, py::ssize_t{sizeof(double)}},
                                                  xyz.data(), self));
           }, "float64 (N, 3): the same points at full precision (no copy)")
      .def_property_readonly("source", [](py::object self) {
             FrameHolder& h = self.cast<FrameHolder&>();
             const auto& s = h.frame().source;
             static_assert(sizeof(contracts::PointSource) == 1);
             const auto* p = reinterpret_cast<const std::uint8_t*>(s.data());
             if (h.view) return read_only(py::array_t<std::uint8_t>(static_cast<py::ssize_t>(s.size()), p));
             return read_only(py::array_t<std::uint8_t>(static_cast<py::ssize_t>(s.size()), p, self));
           }, "uint8 (N,): 0 raw LiDAR point, 1 virtual cue")
      .def_property_readonly("sensor_points", [](py::object self) {
             FrameHolder& h = self.cast<FrameHolder&>();
             const auto n = static_cast<py::ssize_t>(h.frame().sensor_points.size());
             return read_only(py::array_t<float>({n, py::ssize_t{3}}, sensor32(h), self));
           }, "float32 (N_raw, 3): the raw scan in the LiDAR sensor frame (what the cue generator projects)")
      .def_property_readonly("intensity", [](py::object self) {
             FrameHolder& h = self.cast<FrameHolder&>();
             const auto& v = h.frame().sensor_points.intensity;
             if (h.view) return read_only(py::array_t<float>(static_cast<py::ssize_t>(v.size()), v.data()));
             return read_only(py::array_t<float>(static_cast<py::ssize_t>(v.size()), v.data(), self));
           }, "float32 (N_raw,): the raw points' intensity")
      .def_property_readonly("num_points", [](const FrameHolder& h) { return h.frame().num_points(); })
      .def_property_readonly("num_cues", [](const FrameHolder& h) { return h.frame().num_cues(); })
      .def_property_readonly("lidar2ego", [](const FrameHolder& h) { return matrix_array(h.frame().lidar2ego); }, "4 x 4")
      .def_property_readonly("ego2global", [](const FrameHolder& h) { return matrix_array(h.frame().ego2global); }, "4 x 4, at the LiDAR timestamp")
      .def_property_readonly("lidar2global", [](const FrameHolder& h) { return matrix_array(h.frame().lidar2global()); }, "4 x 4")
      .def_property_readonly("cameras", [](const FrameHolder& h) { return h.frame().cameras; }, "the cameras with a keyframe (CAM_FRONT first)")
      .def("__len__", [](const FrameHolder& h) { return h.frame().num_points(); })
      .def("__repr__", [](const FrameHolder& h) {
        return "Frame(sample " + h.frame().sample_token.str() + ", " + std::to_string(h.frame().num_points()) + " points, " +
               std::to_string(h.frame().num_cues()) + " cues)";
      });

  py::class_<TrackletRef>(m, "Tracklet", "One tracklet of the protocol: an instance's keyframes from its first annotation on.")
      .def_property_readonly("instance_token", [](const TrackletRef& t) { return t.get().instance_token.str(); })
      .def_property_readonly("category", [](const TrackletRef& t) { return t.get().category; }, "tracking category: Car, ...")
      .def_property_readonly("category_name", [](const TrackletRef& t) { return t.get().category_name; }, "nuScenes name, e.g. vehicle.car")
      .def_property_readonly("scene_name", [](const TrackletRef& t) { return t.get().scene_name; })
      .def("__len__", [](const TrackletRef& t) { return t.get().frames.size(); })
      .def_property_readonly("sample_tokens", [](const TrackletRef& t) {
             std::vector<std::string> out;
             for (const auto& f : t.get().frames) out.push_back(f.sample_token.str());
             return out;
           })
      .def_property_readonly("annotation_tokens", [](const TrackletRef& t) {
             std::vector<std::string> out;
             for (const auto& f : t.get().frames) out.push_back(f.annotation_token.str());
             return out;
           })
      .def_property_readonly("timestamps", [](const TrackletRef& t) {
             return per_frame<std::int64_t>(t, [](const contracts::TrackletFrame& f) { return f.timestamp; });
           }, "int64 (N,) [us]")
      .def_property_readonly("num_lidar_pts", [](const TrackletRef& t) {
             return per_frame<std::int32_t>(t, [](const contracts::TrackletFrame& f) { return f.num_lidar_pts; });
           }, "int32 (N,): each annotation's own LiDAR point count")
      .def_property_readonly("ego_distance", [](const TrackletRef& t) {
             return per_frame<double>(t, [](const contracts::TrackletFrame& f) { return f.ego_distance; });
           }, "float64 (N,): box centre to ego position [m]")
      .def_property_readonly("boxes", [](const TrackletRef& t) {
             const auto& fr = t.get().frames;
             py::array_t<double> a({static_cast<py::ssize_t>(fr.size()), py::ssize_t{7}});
             auto v = a.mutable_unchecked<2>();
             for (std::size_t i = 0; i < fr.size(); ++i) {
               const Box& b = fr[i].gt_box;
               const auto r = static_cast<py::ssize_t>(i);
               for (int k = 0; k < 3; ++k) v(r, k) = b.center[k], v(r, 3 + k) = b.wlh[k];
               v(r, 6) = b.yaw();
             }
             return a;
           }, "float64 (N, 7): the ground-truth boxes, x, y, z, w, l, h, yaw (global frame)")
      .def_property_readonly("rotations", [](const TrackletRef& t) {
             const auto& fr = t.get().frames;
             py::array_t<double> a({static_cast<py::ssize_t>(fr.size()), py::ssize_t{4}});
             auto v = a.mutable_unchecked<2>();
             for (std::size_t i = 0; i < fr.size(); ++i) {
               const auto q = to_wxyz(fr[i].gt_box.orientation);
               for (std::size_t k = 0; k < 4; ++k) v(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(k)) = q[k];
             }
             return a;
           }, "float64 (N, 4): the ground-truth rotations as quaternions (w, x, y, z)")
      .def("box", [](const TrackletRef& t, long i) {
             const auto n = static_cast<long>(t.get().frames.size());
             if (i < 0) i += n;
             if (i < 0 || i >= n) throw py::index_error("frame index out of range");
             return t.get().frames[static_cast<std::size_t>(i)].gt_box;
           }, py::arg("i"), "the ground-truth Box of frame i")
      .def_property_readonly("first_box", [](const TrackletRef& t) { return FirstBoxView{contracts::first_box(t.get())}; },
                             "what a tracker's init() is given")
      .def("frame", [](const TrackletRef& t, long i, bool points) {
             const auto n = static_cast<long>(t.get().frames.size());
             if (i < 0) i += n;
             if (i < 0 || i >= n) throw py::index_error("frame index out of range");
             return frame_of(t.set->dataset, t.get().frames[static_cast<std::size_t>(i)].keyframe, points);
           }, py::arg("i"), py::arg("points") = true, "frame i as a tracker sees it (points=False: poses and cameras only)")
      .def("__repr__", [](const TrackletRef& t) {
        return "Tracklet(" + t.get().category + ", " + t.get().instance_token.str() + ", " + std::to_string(t.get().frames.size()) + " frames)";
      });

  py::class_<TrackletsHolder, TrackletsRef>(m, "Tracklets", "The protocol's tracklets of one selection (Dataset.tracklets).")
      .def("__len__", [](const TrackletsHolder& s) { return s.set.tracklets.size(); })
      .def("__getitem__", [](const TrackletsRef& s, long i) {
             const auto n = static_cast<long>(s->set.tracklets.size());
             if (i < 0) i += n;
             if (i < 0 || i >= n) throw py::index_error("tracklet index out of range");
             return TrackletRef{s, static_cast<std::size_t>(i)};
           })
      .def("__iter__", [](const TrackletsRef& s) {
             py::list items;
             for (std::size_t i = 0; i < s->set.tracklets.size(); ++i) items.append(py::cast(TrackletRef{s, i}));
             return py::iter(items);
           })
      .def_property_readonly("categories", [](const TrackletsHolder& s) { return s.categories; })
      .def("fingerprint", [](const TrackletsHolder& s) { return to_python(app::fingerprint_json(s.set.fingerprint)); },
           "the protocol fingerprint, as `sotbench tracklets --json` writes it")
      .def("__repr__", [](const TrackletsHolder& s) {
        return "Tracklets(" + std::to_string(s.set.tracklets.size()) + " tracklets, split " + s.set.fingerprint.split + ")";
      });

  py::class_<DatasetHandle, DatasetRef>(m, "Dataset",
                                        "A nuScenes version in the devkit layout (real, or made by `sotbench generate`): "
                                        "<dataroot>/<version>/*.json. Usable as a context manager (closed at exit).")
      .def(py::init([](const py::object& dataroot, const std::string& version, int threads) {
             if (threads < 0) throw py::value_error("threads must be >= 0 (0 = all)");
             auto h = std::make_shared<DatasetHandle>();
             const std::string root = path_of(dataroot, "dataroot");
             nuscenes::LoadOptions load;
             load.threads = threads;
             py::gil_scoped_release release;
             h->dataset = std::make_unique<nuscenes::Dataset>(nuscenes::Dataset::open(root, version, load));
             return h;
           }),
           py::arg("dataroot"), py::arg("version") = "v1.0-trainval", py::arg("threads") = 0,
           "Dataset(dataroot, version='v1.0-trainval', threads=0): loads the tables (InputError for a missing or malformed one)")
      .def_property_readonly("dataroot", [](const DatasetHandle& h) { return h.get().dataroot(); })
      .def_property_readonly("version", [](const DatasetHandle& h) { return h.get().version(); })
      .def_property_readonly("closed", [](const DatasetHandle& h) { return h.dataset == nullptr; })
      .def("close", [](DatasetHandle& h) { h.dataset.reset(); },
           "frees the tables; Tracklets made from it stop working, Frames already made stay valid")
      .def("__enter__", [](const DatasetRef& h) { return h; })
      .def("__exit__", [](DatasetHandle& h, const py::args&) { h.dataset.reset(); })
      .def("scenes", [](const DatasetHandle& h) {
             std::vector<std::string> out;
             for (const auto& s : h.get().tables().scene) out.push_back(s.name);
             return out;
           }, "the scene names, in table order")
      .def("tracklets", [](const DatasetRef& h, const std::string& split, const std::optional<std::vector<std::string>>& scenes,
                           const std::optional<std::vector<std::string>>& categories) {
             const nuscenes::Dataset& d = h->get();
             auto s = std::make_shared<TrackletsHolder>();
             s->dataset = h;
             const app::DatasetOptions o = selection_of(split, scenes, categories);
             py::gil_scoped_release release;
             app::SelectedTracklets selected = app::select_tracklets(o, d);
             s->set = std::move(selected.set);
             s->categories = std::move(selected.categories);
             return s;
           },
           py::arg("split") = "val", py::arg("scenes") = py::none(), py::arg("categories") = py::none(),
           "the protocol's tracklets (PROTOCOL section 2) of a split ('val', 'mini_val', 'all', ...) or of explicit scenes, "
           "for the given tracking categories (default: all seven)")
      .def("fingerprint", [](const DatasetHandle& h, const std::string& split, const std::optional<std::vector<std::string>>& scenes,
                             const std::optional<std::vector<std::string>>& categories) {
             const app::DatasetOptions o = selection_of(split, scenes, categories ? categories : std::vector<std::string>{"all"});
             app::SelectedTracklets selected;
             {
               py::gil_scoped_release release;
               selected = app::select_tracklets(o, h.get());
             }
             return to_python(app::fingerprint_json(selected.set.fingerprint));
           },
           py::arg("split") = "val", py::arg("scenes") = py::none(), py::arg("categories") = py::none(),
           "the protocol fingerprint of a selection (tracklets and frames per category), as `sotbench tracklets --json` writes it")
      .def("frame", [](const DatasetRef& h, const std::string& sample_token, bool points) {
             const contracts::Dataset& d = h->get();
             const auto token = Token::parse(sample_token);
             if (!token || token->is_null()) throw InputError("", "sample_token", "not a token (32 hex digits): '" + sample_token + "'");
             return frame_of(h, d.keyframe_of(*token), points);
           },
           py::arg("sample_token"), py::arg("points") = true, "the keyframe of a sample as a tracker sees it")
      .def("__repr__", [](const DatasetHandle& h) {
        return h.dataset ? "Dataset(" + h.dataset->dataroot() + ", " + h.dataset->version() + ")" : std::string("Dataset(closed)");
      });
}

}  // namespace sot::python
