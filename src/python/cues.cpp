// sotbench.cues(frame, ...) and sotbench.Cues: the MVCP virtual cues of one keyframe, the same
// generator, configuration reader and mask sources as `sotbench cues`.
#include "src/contracts/protocol.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/cues/config.hpp"
#include "src/cues/cache.hpp"
#include "src/cues/generator.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/masks/mask_source.hpp"
#include "src/cues/mvp_export.hpp"
#include "src/python/bindings.hpp"

namespace sot::python {
namespace {

struct CuesHolder {
  cues::CueSet set;
  FrameRef frame;  ///< the frame they were made for (raw points)
};
using CuesRef = std::shared_ptr<CuesHolder>;

// Where the frame's annotated boxes are (oracle masks): its dataset's sample; none for a frame of no dataset.
cues::KeyframeOrigin origin_of(const FrameHolder& h) {
  if (!h.dataset) return {};
  const contracts::Dataset& d = h.dataset->get();
  return {&d, d.keyframe_of(h.frame().sample_token)};
}

template <class F>
py::array_t<std::int32_t> ints(const cues::CueSet& s, F f) {
  py::array_t<std::int32_t> a(static_cast<py::ssize_t>(s.cues.size()));
  auto v = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < s.cues.size(); ++i) v(static_cast<py::ssize_t>(i)) = f(s.cues[i]);
  return a;
}

}  // namespace

void bind_cues(py::module_& m) {
  py::class_<CuesHolder, CuesRef>(m, "Cues", "The virtual cues of one keyframe (sotbench.cues), in the generator's order: camera by "
                                             "camera, mask by mask, in draw order.")
      .def("__len__", [](const CuesHolder& c) { return c.set.cues.size(); })
      .def_property_readonly("points", [](const CuesHolder& c) { return xyz_array(c.set.global_xyz()); }, "float64 (M, 3), global frame [m]")
      .def_property_readonly("lidar_points", [](const CuesHolder& c) { return xyz_array(c.set.lidar_xyz()); }, "float64 (M, 3), LiDAR frame [m]")
      .def_property_readonly("without_file", [](const CuesHolder& c) { return c.set.without_file; },
                             "virtual points from files: True when the keyframe had no file (virtual_points_missing='none'): no cues")
      .def_property_readonly("camera", [](const CuesHolder& c) { return ints(c.set, [](const cues::Cue& q) { return q.camera; }); },
                             "int32 (M,): index into Frame.cameras")
      .def_property_readonly("mask", [](const CuesHolder& c) { return ints(c.set, [](const cues::Cue& q) { return q.mask; }); },
                             "int32 (M,): instance index in the camera's mask file")
      .def_property_readonly("source_point", [](const CuesHolder& c) { return ints(c.set, [](const cues::Cue& q) { return q.source_point; }); },
                             "int32 (M,): scan column whose depth the cue took")
      .def_property_readonly("pixels", [](const CuesHolder& c) {
             py::array_t<std::int32_t> a({static_cast<py::ssize_t>(c.set.cues.size()), py::ssize_t{2}});
             auto v = a.mutable_unchecked<2>();
             for (std::size_t i = 0; i < c.set.cues.size(); ++i) {
               v(static_cast<py::ssize_t>(i), 0) = c.set.cues[i].px;
               v(static_cast<py::ssize_t>(i), 1) = c.set.cues[i].py;
             }
             return a;
           }, "int32 (M, 2): the drawn pixel (x, y) at the masks' resolution")
      .def_property_readonly("depth", [](const CuesHolder& c) {
             py::array_t<float> a(static_cast<py::ssize_t>(c.set.cues.size()));
             auto v = a.mutable_unchecked<1>();
             for (std::size_t i = 0; i < c.set.cues.size(); ++i) v(static_cast<py::ssize_t>(i)) = c.set.cues[i].depth;
             return a;
           }, "float32 (M,): camera depth [m]")
      .def_property_readonly("masks", [](const CuesHolder& c) {
             py::list out;
             for (const cues::MaskSummary& s : c.set.masks) {
               py::dict d;
               d["camera"] = s.camera, d["mask"] = s.mask, d["label"] = s.label, d["score"] = s.score;
               d["lidar_points"] = s.lidar_points, d["range_m"] = s.range_m, d["cues"] = s.cues, d["annotation"] = s.annotation;
               out.append(d);
             }
             return out;
           }, "one dict per mask that passed the filters: camera, mask, label, score, lidar_points, range_m, cues, annotation")
      .def_property_readonly("masks_with_lidar", [](const CuesHolder& c) { return c.set.masks_with_lidar(); })
      .def_property_readonly("frame", [](const CuesHolder& c) {
             auto h = std::make_shared<FrameHolder>();
             h->owned = c.frame->frame();
             h->dataset = c.frame->dataset;
             cues::append_cues(h->owned, c.set);
             return h;
           }, "a new Frame: the raw points followed by these cues (source 1), what a tracker sees with cues on")
      .def("mvp_npy", [](const CuesHolder& c) {
             const std::string bytes = cues::mvp_npy_bytes(c.frame->frame(), c.set, contracts::protocol_names().segmentor_classes);
             return py::bytes(bytes);
           }, "the bytes of the MVCTrack release's .pcd.bin.pkl.npy file, as `sotbench cues --export mvp` writes them")
      .def("__repr__", [](const CuesHolder& c) {
        return "Cues(" + std::string(c.set.without_file ? "no virtual-point file, " : "") + std::to_string(c.set.cues.size()) + " cues from " + std::to_string(c.set.masks.size()) + " masks)";
      });

  m.def(
      "cues",
      [](const FrameRef& frame, const std::optional<std::string>& masks_given, std::optional<int> lambda, std::optional<int> strategy,
         std::optional<std::string> association, std::optional<std::string> resolution, std::optional<std::uint64_t> seed,
         const py::object& config, const std::string& virtual_points, const std::optional<std::string>& virtual_points_missing,
         std::optional<double> virtual_points_min_score) {
        if (!frame) throw py::type_error("cues: frame must be a sotbench.Frame, not None");
        if (frame->frame().num_cues() > 0) throw py::value_error("cues: the frame already holds cues (give a frame with raw points only)");
        // Where the cues come from, checked as `sotbench cues --virtual-points` checks it.
        cues::VirtualPoints points = cues::VirtualPoints::parse(virtual_points, "virtual_points");
        if (points.from_files()) {
          const std::pair<const char*, bool> generator[] = {{"masks", masks_given.has_value()}, {"lambda_", lambda.has_value()},
                                                            {"strategy", strategy.has_value()}, {"association", association.has_value()},
                                                            {"resolution", resolution.has_value()}, {"seed", seed.has_value()},
                                                            {"config", !config.is_none()}};
          for (const auto& [name, given] : generator)
            if (given)
              throw InputError("", name, "does not apply to virtual points read from files (virtual_points " + virtual_points +
                                             "): the files hold the cues as their generator made them");
          if (virtual_points_missing && *virtual_points_missing != "error" && *virtual_points_missing != "none")
            throw InputError("", "virtual_points_missing", "expected 'error' or 'none', got " + quote_for_error(*virtual_points_missing));
          if (virtual_points_min_score && !(*virtual_points_min_score >= 0.0 && *virtual_points_min_score <= 1.0))
            throw InputError("", "virtual_points_min_score", "expected a number in 0..1");
          points.missing_none = virtual_points_missing.value_or("error") == "none";
          points.min_score = virtual_points_min_score.value_or(0.0);
        } else if (virtual_points_missing || virtual_points_min_score) {
          throw InputError("", virtual_points_missing ? "virtual_points_missing" : "virtual_points_min_score",
                           "applies to virtual points read from files only (virtual_points='mvp' or 'mvp:DIR')");
        }
        const std::string masks = masks_given.value_or("files");
        // The configuration as `sotbench cues` builds it: the file (here a dict), then the overrides.
        cues::CueConfig cfg;
        if (!config.is_none()) cfg = cues::read_cue_config(to_json(config, "cues: config"), "config");
        cfg = cues::with_overrides(cfg, {lambda, strategy, association, seed}, "cues()");
        masks::MaskSource source = masks::MaskSource::parse(masks, "masks");
        if (resolution && !resolution->empty()) source.set_resolution(*resolution, "resolution");
        const cues::KeyframeOrigin origin = origin_of(*frame);
        auto out = std::make_shared<CuesHolder>();
        out->frame = frame;
        py::gil_scoped_release release;
        out->set = cues::keyframe_cues(frame->frame(), origin, source, points, cfg);
        return out;
      },
      py::arg("frame"), py::kw_only(), py::arg("masks") = py::none(), py::arg("lambda_") = py::none(), py::arg("strategy") = py::none(),
      py::arg("association") = py::none(), py::arg("resolution") = py::none(), py::arg("seed") = py::none(),
      py::arg("config") = py::none(), py::arg("virtual_points") = "generated", py::arg("virtual_points_missing") = py::none(),
      py::arg("virtual_points_min_score") = py::none(),
      "MVCP virtual cues of a frame, identical to `sotbench cues` with the same options. masks: 'files' (the dataset's mask "
      "files), 'files@800x450' (a mask set: the generator's segmentor run at that image size, masks@800x450/), 'oracle' (from "
      "the annotated boxes), 'coco:FILE' or 'png:DIR'; lambda_ (cues per mask), strategy (1, 2, 3), "
      "association ('nearest', 'median', 'front', 'robust'), resolution ('800x450'), seed: override config (a dict of the "
      "cue configuration's keys, `sotbench cues --print-config`); masks defaults to 'files'. virtual_points: 'generated', or "
      "'mvp' / 'mvp:DIR' to read the MVP / MVCTrack release's .pkl.npy files instead (then none of the generator's options "
      "apply; virtual_points_missing 'error' or 'none', virtual_points_min_score 0..1). InputError for a missing or malformed "
      "mask or virtual-point file.");
}

}  // namespace sot::python
