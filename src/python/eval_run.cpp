// sotbench.evaluate / Evaluation (the engine of `sotbench eval`) and sotbench.run (the runner of
// `sotbench run`, with trackers written in Python run in process).
#include <signal.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "src/contracts/protocol.hpp"
#include "eval/report.hpp"
#include "src/app/eval_command.hpp"
#include "src/app/options.hpp"
#include "src/app/run_command.hpp"
#include "src/contracts/records.hpp"
#include "src/core/error.hpp"
#include "src/python/bindings.hpp"
#include "src/trackers/registry.hpp"

namespace sot::python {
namespace {

// ---- evaluate ---------------------------------------------------------------------------------

struct EvaluationHolder {
  app::EvalRequest request;
  app::EvalSettings settings;
  eval::EvalResult result;
};
using EvaluationRef = std::shared_ptr<EvaluationHolder>;

// What the predictions argument stands for: files, or records given as Python dicts.
struct Predictions {
  std::vector<std::string> files;
  std::string jsonl;  ///< records given in memory, one JSON line each
  bool in_memory = false;
};

Predictions predictions_of(const py::handle& p) {
  Predictions out;
  if (p.is_none()) throw py::type_error("evaluate: predictions must be a path, a list of paths, a run() result or a list of records, not None");
  if (py::isinstance<py::dict>(p)) {  // a run() result
    const py::dict d = py::reinterpret_borrow<py::dict>(p);
    if (!d.contains("predictions")) throw py::type_error("evaluate: a dict of predictions must be a run() result (key 'predictions')");
    out.files.push_back(path_of(d["predictions"], "evaluate: predictions"));
    return out;
  }
  if (py::isinstance<py::str>(p) || py::isinstance(p, py::module_::import("os").attr("PathLike"))) {
    out.files.push_back(path_of(p, "evaluate: predictions"));
    return out;
  }
  if (!py::isinstance<py::list>(p) && !py::isinstance<py::tuple>(p))
    throw py::type_error("evaluate: predictions must be a path, a list of paths, a run() result or a list of records");
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(p);
  if (seq.size() == 0) throw py::value_error("evaluate: predictions is empty");
  const bool records = py::isinstance<py::dict>(seq[0]);
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const py::object item = seq[i];
    if (records != py::isinstance<py::dict>(item))
      throw py::type_error("evaluate: predictions mixes records (dicts) and paths (item " + std::to_string(i) + ")");
    if (records)
      out.jsonl += to_json(item, "evaluate: predictions[" + std::to_string(i) + "]").dump() + "\n";
    else
      out.files.push_back(path_of(item, "evaluate: predictions[" + std::to_string(i) + "]"));
  }
  out.in_memory = records;
  return out;
}

py::object evaluate(const py::object& predictions, const DatasetRef& dataset, const std::string& split,
                    const std::optional<std::vector<std::string>>& scenes, const std::optional<std::vector<std::string>>& categories,
                    const std::string& overlap, const std::string& error, const std::vector<double>& range_edges,
                    const std::vector<int>& density_edges, double static_threshold, const std::vector<std::string>& by_var,
                    bool floors, bool allow_missing, const std::string& tracker, bool paper,
                    const std::string& paper_table, const std::map<std::string, std::string>& paper_names, bool json_tracklets,
                    int threads) {
  if (!dataset) throw py::type_error("evaluate: dataset must be a sotbench.Dataset, not None");
  if (threads < 0) throw py::value_error("evaluate: threads must be >= 0 (0 = all)");
  const auto& d = dataset->get();  // the devkit folder the evaluation opens again
  auto h = std::make_shared<EvaluationHolder>();
  app::EvalRequest& r = h->request;
  r.data.dataroot = d.dataroot();
  r.data.version = d.version();
  r.data.split = split;
  if (scenes) r.data.scenes = *scenes;
  r.data.categories = categories ? *categories : contracts::protocol_names().table1_categories;
  r.data.threads = threads;
  r.overlap = overlap;
  r.error = error;
  r.breakdowns.range_edges = range_edges;
  r.breakdowns.density_edges = density_edges;
  r.breakdowns.static_threshold_m = static_threshold;
  r.breakdowns.variables = by_var;
  r.report.floors = floors;
  r.report.paper = paper;
  r.report.paper_table = paper_table;
  r.report.paper_names = paper_names;
  r.allow_missing = allow_missing;
  r.default_tracker = tracker;
  r.json_tracklets = json_tracklets;
  // Errors name this function's keywords.
  r.names = {{"range_edges", "range_edges"}, {"density_edges", "density_edges"}, {"static_threshold_m", "static_threshold"},
             {"variables", "by_var"},        {"paper_table", "paper_table"},     {"paper_names", "paper_names"},
             {"overlap", "overlap"},         {"error", "error"},           {"allow_missing", "allow_missing=True"}};
  const Predictions p = predictions_of(predictions);
  r.predictions = p.files;
  h->settings = app::eval_settings_of(r);
  py::gil_scoped_release release;
  std::vector<contracts::TrackRecordSet> sets;
  if (p.in_memory)
    sets.push_back(contracts::parse_records_jsonl(p.jsonl, "predictions (records)", tracker.empty() ? "python" : tracker));
  else
    sets = app::read_predictions(r);
  const app::SelectedTracklets selected = app::select_tracklets(r.data, d);
  h->result = app::score_records(selected.set, selected.categories, r.data.dataroot, sets, h->settings.config, r.names);
  py::gil_scoped_acquire acquire;
  return py::cast(h);
}

// ---- in-process Python trackers ------------------------------------------------------------------

// Stops a run from inside: Ctrl-C during run(), or a Python tracker raising an exception that is
// not an Exception (KeyboardInterrupt, SystemExit). Not a TrackerError, so the runner does not
// record it as a failure of the tracklet: it ends the run, with the finished tracklets kept.
struct RunStopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A Python object whose last reference may be dropped by any thread: the GIL is taken for it.
struct PyObjectRef {
  py::object object;
  explicit PyObjectRef(py::object o) : object(std::move(o)) {}
  ~PyObjectRef() {
    py::gil_scoped_acquire acquire;
    object = py::object();
  }
};

// One line naming the Python exception, for a TrackerError.
std::string exception_line(const py::error_already_set& e) {
  std::string type = "Exception";
  try {
    type = py::str(e.type().attr("__name__"));
  } catch (...) {
  }
  std::string text = py::str(e.value());
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return type + ": " + text;
}

// A box as a client of the external protocol (point_frame "global") reads it from its message: moved
// by the identity pose (Box::transformed) and its quaternion written out and read back
// (box_rotation_wxyz), so a Python tracker computes with the same numbers either way.
Box as_sent(const Box& b) {
  Box out = b.transformed(Transform::Identity());
  out.orientation = box_rotation_wxyz(to_wxyz(out.orientation));
  return out;
}

class PythonTracker : public trackers::Tracker {
 public:
  PythonTracker(std::shared_ptr<PyObjectRef> cls, const nlohmann::json& params, std::string name) : name_(std::move(name)) {
    py::gil_scoped_acquire acquire;
    try {
      py::object instance;
      if (params.empty()) {
        instance = cls->object();
      } else {
        const py::dict kwargs = to_python(params).cast<py::dict>();
        instance = cls->object(**kwargs);
      }
      for (const char* method : {"init", "track"})
        if (!py::hasattr(instance, method) || !PyCallable_Check(instance.attr(method).ptr()))
          throw trackers::TrackerError("Python tracker '" + name_ + "': its class has no method " + method + "()");
      instance_ = std::make_unique<PyObjectRef>(std::move(instance));
    } catch (py::error_already_set& e) {
      throw trackers::TrackerError("Python tracker '" + name_ + "': the class cannot be made: " + exception_line(e));
    }
  }
  ~PythonTracker() override = default;

  void init(const contracts::Frame& frame, const contracts::FirstBox& first) override {
    py::gil_scoped_acquire acquire;
    contracts::FirstBox sent = first;
    sent.box = as_sent(first.box);
    call("init", frame, [&](const py::object& f) { return instance_->object.attr("init")(f, FirstBoxView{sent}); });
  }

  trackers::TrackOutput track(const contracts::Frame& frame, const Box& reference) override {
    py::gil_scoped_acquire acquire;
    const py::object result = call("track", frame, [&](const py::object& f) { return instance_->object.attr("track")(f, as_sent(reference)); });
    return output_of(result, reference);
  }

 private:
  template <class F>
  py::object call(const char* method, const contracts::Frame& frame, F f) {
    auto holder = std::make_shared<FrameHolder>();
    holder->view = &frame;
    py::object py_frame = py::cast(holder);
    py::object result;
    try {
      result = f(py_frame);
    } catch (py::error_already_set& e) {
      holder->detach();
      if (!e.matches(PyExc_Exception)) throw RunStopped(exception_line(e));
      throw trackers::TrackerError("Python tracker '" + name_ + "': " + method + "(): " + exception_line(e));
    }
    if (py_frame.ref_count() > 1) holder->detach();  // the tracker kept it: it must outlive the runner's frame
    return result;
  }

  // The reply as the external protocol reads a `box` message: a Box, or a dict with center and
  // one of yaw / rotation, optionally fallback and points_used; the size stays the reference's.
  trackers::TrackOutput output_of(const py::object& r, const Box& reference) const {
    const std::string where = "Python tracker '" + name_ + "': track() returned ";
    trackers::TrackOutput out;
    // The arithmetic of the external tracker's reply with point_frame "global": the box is moved
    // into the sent frame and back by the identity pose, which writes the quaternion in one sign
    // (Box::transformed), so the records of both ways are the same bytes.
    const Transform identity = Transform::Identity();
    out.box = reference.transformed(identity);
    try {
      if (py::isinstance<Box>(r)) {
        const Box& b = r.cast<const Box&>();
        out.box.center = b.center;
        out.box.orientation = box_rotation_wxyz(to_wxyz(b.orientation));
      } else if (py::isinstance<py::dict>(r)) {
        const py::dict d = r.cast<py::dict>();
        for (const auto& [k, v] : d) {
          const std::string key = py::str(k);
          if (key != "center" && key != "yaw" && key != "rotation" && key != "fallback" && key != "points_used")
            throw trackers::TrackerError(where + "an unknown key '" + key + "' (center, yaw or rotation, fallback, points_used)");
        }
        if (!d.contains("center")) throw trackers::TrackerError(where + "a dict without 'center'");
        const auto c = d["center"].cast<std::vector<double>>();
        if (c.size() != 3) throw trackers::TrackerError(where + "a center of " + std::to_string(c.size()) + " numbers (3 expected)");
        out.box.center = Eigen::Vector3d(c[0], c[1], c[2]);
        if (d.contains("yaw") == d.contains("rotation")) throw trackers::TrackerError(where + "a dict with not exactly one of 'yaw' and 'rotation'");
        if (d.contains("yaw")) {
          out.box.orientation = yaw_quaternion(d["yaw"].cast<double>());
        } else {
          const auto q = d["rotation"].cast<std::vector<double>>();
          if (q.size() != 4) throw trackers::TrackerError(where + "a rotation of " + std::to_string(q.size()) + " numbers (w, x, y, z expected)");
          try {
            out.box.orientation = box_rotation_wxyz({q[0], q[1], q[2], q[3]});
          } catch (const std::invalid_argument&) {
            throw trackers::TrackerError(where + "a rotation that is not a unit quaternion [w, x, y, z]");
          }
        }
        if (d.contains("fallback")) out.fallback = d["fallback"].cast<bool>();
        if (d.contains("points_used")) {
          out.points_used = d["points_used"].cast<int>();
          if (out.points_used < 0) throw trackers::TrackerError(where + "points_used < 0");
        }
      } else {
        throw trackers::TrackerError(where + "a " + std::string(py::str(py::type::of(r).attr("__name__"))) +
                                     " (a sotbench.Box or a dict with center and yaw or rotation expected)");
      }
    } catch (const py::cast_error&) {
      throw trackers::TrackerError(where + "a value of the wrong type (center: 3 numbers, yaw: a number, rotation: 4 numbers)");
    }
    out.box = out.box.transformed(identity);
    if (!out.box.center.allFinite() || !out.box.orientation.coeffs().allFinite()) throw trackers::TrackerError(where + "a box that is not finite");
    return out;
  }

  std::string name_;
  std::unique_ptr<PyObjectRef> instance_;
};

// The Python trackers of one run() in the registry, removed again however the run ends.
class PythonTrackers {
 public:
  explicit PythonTrackers(const py::dict& trackers) {
    trackers::register_builtin_trackers();
    for (const auto& [k, v] : trackers) {
      if (!py::isinstance<py::str>(k)) throw py::type_error("run: trackers must map names (str) to classes");
      const std::string name = py::str(k);
      if (const std::string problem = contracts::label_problem(name); !problem.empty())
        throw py::value_error("run: trackers['" + name + "']: the name is the records' default label, which " + problem);
      if (trackers::registry().find(name))
        throw py::value_error("run: trackers['" + name + "']: the name of a tracker sotbench already has; choose another");
      if (!PyCallable_Check(v.ptr())) throw py::type_error("run: trackers['" + name + "'] must be a class (callable), got " +
                                                           std::string(py::str(py::type::of(v).attr("__name__"))));
      auto cls = std::make_shared<PyObjectRef>(py::reinterpret_borrow<py::object>(v));
      std::string qualname = py::str(py::getattr(v, "__qualname__", py::str("?")));
      trackers::TrackerSpec s;
      s.name = name;
      s.summary = "Python class " + qualname + ", run in process";
      s.cacheable = false;  // the class can change while its name and parameters stay
      s.describe = [] { return nlohmann::ordered_json::object(); };
      s.normalise = [name](const nlohmann::json& j, const std::string& file) {
        if (!j.is_object()) throw InputError(file, "params", "the parameters of Python tracker '" + name + "' must be an object (its class's keyword arguments)");
        return j;
      };
      s.make = [cls, name](const nlohmann::json& j, const std::string&) -> std::unique_ptr<trackers::Tracker> {
        return std::make_unique<PythonTracker>(cls, j, name);
      };
      trackers::registry().add(std::move(s));
      names_.push_back(name);
    }
  }
  ~PythonTrackers() {
    for (const std::string& n : names_) trackers::registry().remove(n);
  }
  PythonTrackers(const PythonTrackers&) = delete;
  PythonTrackers& operator=(const PythonTrackers&) = delete;

 private:
  std::vector<std::string> names_;
};

std::atomic<bool> g_run_in_progress{false};
volatile sig_atomic_t g_interrupted = 0;
extern "C" void on_sigint(int) { g_interrupted = 1; }

// For the duration of a run: one run at a time in the process (the tracker registry is shared), and
// Ctrl-C noted by our own handler (Python's runs only between bytecodes of the main thread, which
// waits in C++ during the run), turned into KeyboardInterrupt after the run has stopped.
class RunScope {
 public:
  RunScope() {
    if (g_run_in_progress.exchange(true))
      throw py::value_error("run: another sotbench.run is in progress in this process (a tracker or a thread cannot start one)");
    g_interrupted = 0;
    struct sigaction action {};
    action.sa_handler = on_sigint;
    sigemptyset(&action.sa_mask);
    installed_ = ::sigaction(SIGINT, &action, &previous_) == 0;
  }
  ~RunScope() {
    if (installed_) ::sigaction(SIGINT, &previous_, nullptr);
    g_run_in_progress = false;
  }
  RunScope(const RunScope&) = delete;
  RunScope& operator=(const RunScope&) = delete;

 private:
  struct sigaction previous_ {};
  bool installed_ = false;
};

py::object run(const py::object& config, const py::object& trackers, const py::object& out, const py::object& dataroot,
               const std::optional<std::string>& version, int threads, bool resume, bool strict, bool paper,
               const py::object& cue_cache, const py::object& track_cache, const std::optional<std::string>& masks,
               const std::string& shard, bool progress) {
  if (threads < 0) throw py::value_error("run: threads must be >= 0 (0 = all)");
  app::RunRequest r;
  if (config.is_none()) throw py::type_error("run: config must be a path or a dict, not None");
  if (py::isinstance<py::dict>(config)) {
    r.config_json = to_json(config, "run: config");
    r.config = "config (dict)";
  } else {
    r.config = path_of(config, "run: config");
  }
  if (!out.is_none()) r.out = path_of(out, "run: out");
  if (!dataroot.is_none()) r.dataroot = path_of(dataroot, "run: dataroot");
  if (version) r.version = *version;
  r.threads = threads;
  r.resume = resume;
  r.strict = strict;
  r.paper = paper;
  if (!cue_cache.is_none()) r.cue_cache = path_of(cue_cache, "run: cue_cache");
  if (!track_cache.is_none()) {
    r.track_cache = path_of(track_cache, "run: track_cache");
    r.track_cache_given = true;
  }
  if (masks) r.masks = *masks, r.masks_given = true;
  r.shard = shard;
  r.progress = progress;
  py::dict given;
  if (!trackers.is_none()) {
    if (!py::isinstance<py::dict>(trackers)) throw py::type_error("run: trackers must be a dict {name: class}");
    given = trackers.cast<py::dict>();
  }
  const RunScope scope;
  const PythonTrackers registered(given);
  r.after_tracklet = [] {
    if (g_interrupted) throw RunStopped("KeyboardInterrupt: Ctrl-C");
  };
  app::RunResult result;
  try {
    py::gil_scoped_release release;
    result = app::run_command(r);
  } catch (const RunStopped& e) {
    const std::string text = std::string(e.what()) + " (the run stopped; its finished tracklets are kept: run again with resume=True)";
    if (std::string(e.what()).rfind("KeyboardInterrupt", 0) != 0) throw std::runtime_error(text);
    PyErr_SetString(PyExc_KeyboardInterrupt, text.c_str());
    throw py::error_already_set();
  }
  py::dict d;
  d["out"] = result.out;
  d["predictions"] = (std::filesystem::path(result.out) / "predictions.jsonl").string();
  d["report"] = result.evaluated ? py::object(py::str((std::filesystem::path(result.out) / "report").string())) : py::none();
  d["evaluated"] = result.evaluated;
  d["tracklets"] = result.tracklets;
  d["failures"] = result.failures;
  d["frames"] = result.frames;
  d["seconds"] = result.seconds;
  py::object results = py::none();
  if (result.evaluated) {
    std::ifstream in(std::filesystem::path(result.out) / "report" / "results.json");
    std::stringstream text;
    text << in.rdbuf();
    results = py::module_::import("json").attr("loads")(text.str());
  }
  d["results"] = results;
  return d;
}

}  // namespace

void bind_eval_run(py::module_& m) {
  py::class_<EvaluationHolder, EvaluationRef>(m, "Evaluation", "Scores of predictions (sotbench.evaluate), as `sotbench eval` computes them.")
      .def_property_readonly("results", [](const EvaluationHolder& h) {
             return py::module_::import("json").attr("loads")(eval::render_json(h.result, h.settings.report));
           }, "a dict: exactly what results.json holds")
      .def("markdown", [](const EvaluationHolder& h) { return eval::render_markdown(h.result, h.settings.report); }, "report.md's text")
      .def("write_reports", [](const EvaluationHolder& h, const py::object& out, bool plots) {
             const std::string dir = path_of(out, "write_reports: out");
             std::vector<app::ReadInput> inputs{{"the dataset", h.request.data.dataroot}};
             for (const std::string& p : h.request.predictions) inputs.push_back({"predictions", p});
             app::check_output_path("out", dir, inputs);
             check_output_folder(dir, eval::report_folder_policy());
             eval::ReportOptions report = h.settings.report;
             report.plots = plots;
             py::gil_scoped_release release;
             return eval::write_reports(h.result, dir, report);
           }, py::arg("out"), py::arg("plots") = true,
           "writes report.md, tables.tex, results.csv, tracklets.csv, drift.csv, results.json and the PNG curves into out "
           "(replaced whole, as `sotbench eval --out`); returns the paths");

  m.def("evaluate", &evaluate, py::arg("predictions"), py::arg("dataset"), py::kw_only(), py::arg("split") = "val",
        py::arg("scenes") = py::none(), py::arg("categories") = py::none(), py::arg("overlap") = "reference", py::arg("error") = "3d",
        py::arg("range_edges") = contracts::Breakdowns{}.range_edges, py::arg("density_edges") = contracts::Breakdowns{}.density_edges,
        py::arg("static_threshold") = contracts::Breakdowns{}.static_threshold_m, py::arg("by_var") = std::vector<std::string>{},
        py::arg("floors") = false, py::arg("allow_missing") = false, py::arg("tracker") = "", py::arg("paper") = false,
        py::arg("paper_table") = contracts::ReportSettings{}.paper_table,
        py::arg("paper_names") = std::map<std::string, std::string>{}, py::arg("json_tracklets") = false, py::arg("threads") = 0,
        "OPE Success / Precision of predictions against the protocol's tracklets of `dataset`, with the options of `sotbench "
        "eval` (categories default to Table I's five). predictions: a records file (.jsonl or .csv), a list of them, a run() "
        "result, or a list of record dicts (the JSON-lines fields). Returns an Evaluation.");

  m.def("run", &run, py::arg("config"), py::kw_only(), py::arg("trackers") = py::none(), py::arg("out") = py::none(),
        py::arg("dataroot") = py::none(), py::arg("version") = py::none(), py::arg("threads") = 0, py::arg("resume") = false,
        py::arg("strict") = false, py::arg("paper") = false, py::arg("cue_cache") = py::none(),
        py::arg("track_cache") = py::none(), py::arg("masks") = py::none(), py::arg("shard") = "0/1", py::arg("progress") = true,
        "Runs an experiment config (a path or a dict) as `sotbench run` does, into `out` (default: the config's output). "
        "trackers: {name: class} of trackers written in Python, named in the config like any tracker (their params are the "
        "class's keyword arguments); a fresh instance per tracklet and cue variant gets init(frame, first_box) then "
        "track(frame, reference_box) -> Box or dict(center=..., yaw=... | rotation=..., fallback=..., points_used=...). They "
        "run in process one at a time under the GIL, the C++ trackers in parallel. Returns a dict: out, predictions, report, "
        "evaluated, tracklets, failures, frames, seconds (of the tracking loop), results (results.json as a dict).");
}

}  // namespace sot::python
