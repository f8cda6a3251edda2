// The extension module `sotbench._sotbench` (imported by the package `sotbench`, src/python/sotbench):
// the C++ harness called from Python in process. Errors: every InputError becomes
// sotbench.InputError (a ValueError) with the command line's one-line message; a tracker that
// cannot go on is sotbench.TrackerError (a RuntimeError).
#include "src/core/error.hpp"
#include "src/python/bindings.hpp"
#include "src/trackers/registry.hpp"
#include "src/trackers/tracker.hpp"

PYBIND11_MODULE(_sotbench, m) {
  namespace py = pybind11;
  m.doc() = "sotbench: exact, fast, deterministic evaluation of 3D single-object tracking on nuScenes (C++ core)";
  py::register_exception<sot::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<sot::trackers::TrackerError>(m, "TrackerError", PyExc_RuntimeError);
  sot::python::bind_data(m);
  sot::python::bind_cues(m);
  sot::python::bind_eval_run(m);
  m.def("trackers", [] {
    sot::trackers::register_builtin_trackers();
    py::dict out;
    for (const auto& s : sot::trackers::registry().specs()) out[py::str(s.name)] = s.summary;
    return out;
  }, "the trackers sotbench ships, {name: summary} (`sotbench trackers`)");
  m.def("learned_trackers_status", &sot::trackers::learned_trackers_status,
        "'' when the learned trackers (p2p-lite, m2track-lite) are built in, else why not");
}
