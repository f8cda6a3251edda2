#pragma once
// What the parts of the Python module share: the objects behind `sotbench.Dataset`,
// `sotbench.Frame` and `sotbench.Box`, and the conversions between Python values and the C++ ones.
// Ownership: a Dataset's tables live in a DatasetHandle shared by every Tracklets object made from
// it; a Frame owns its points (arrays given to Python keep the Frame alive, never the dataset), so
// closing a Dataset never leaves an array pointing at freed memory.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/contracts/frame.hpp"
#include "src/core/box.hpp"
#include "datasets/nuscenes/keyframes.hpp"

namespace sot::python {

namespace py = pybind11;

/// An opened dataset; `dataset` is null once closed.
struct DatasetHandle {
  std::unique_ptr<nuscenes::Dataset> dataset;
  /// The dataset, or a ValueError when it is closed.
  const nuscenes::Dataset& get() const;
};
using DatasetRef = std::shared_ptr<DatasetHandle>;

/// A keyframe as Python sees it. An in-process tracker is given a view of the runner's frame
/// (`view`, valid during the call only): the arrays it asks for are copies, and when the tracker
/// keeps the Frame beyond the call the view is copied into `owned` (detach), so a kept Frame stays
/// valid.
struct FrameHolder {
  contracts::Frame owned;
  const contracts::Frame* view = nullptr;
  DatasetRef dataset;  ///< where it came from (oracle masks need the sample's boxes); may be null
  std::vector<float> points32, sensor32;  ///< float32 copies, made on first use
  bool have_points32 = false, have_sensor32 = false;

  const contracts::Frame& frame() const { return view ? *view : owned; }
  void detach();
};
using FrameRef = std::shared_ptr<FrameHolder>;

/// A tracklet's first box as an in-process tracker's init() is given it.
struct FirstBoxView {
  contracts::FirstBox first;
};

/// A JSON value as Python objects (json.loads of its text) and back (json.dumps, NaN refused).
py::object to_python(const nlohmann::json& j);
nlohmann::json to_json(const py::handle& value, const std::string& what);

/// A path argument: str or os.PathLike (TypeError otherwise).
std::string path_of(const py::handle& value, const std::string& what);

/// (N, 3) float64 array of a 3 x N matrix (a copy).
py::array_t<double> xyz_array(const Eigen::Matrix3Xd& xyz);
/// A 4 x 4 float64 array of a pose.
py::array_t<double> matrix_array(const Transform& t);
/// Marks an array read-only and returns it.
py::array read_only(py::array a);

/// A Box from centre, size and one of yaw / rotation (wxyz), checked (ValueError otherwise).
Box make_box(const std::vector<double>& center, const std::vector<double>& wlh, std::optional<double> yaw,
             std::optional<std::vector<double>> rotation);

void bind_data(py::module_& m);     ///< Box, Dataset, Tracklets, Tracklet, Frame, Camera (data.cpp)
void bind_cues(py::module_& m);     ///< cues() and Cues (cues.cpp)
void bind_eval_run(py::module_& m); ///< evaluate(), Evaluation, run() and the in-process trackers (eval_run.cpp)

}  // namespace sot::python
