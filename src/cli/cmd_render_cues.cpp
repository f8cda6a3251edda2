// `sotbench render-cues`: one keyframe's raw points and virtual cues over a camera image and in a
// bird's-eye view around a chosen box, as images; cues coloured by the camera they came from, by
// how they fit their own object's box (src/cues/association_quality.hpp), or all alike (raw vs cue).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/app/dataset_options.hpp"
#include "src/app/options.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/cues/association_quality.hpp"
#include "src/cues/generator.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/cues/projection.hpp"
#include "src/masks/mask_source.hpp"
#include "src/masks/mask_file.hpp"
#include "src/core/png.hpp"
#include "src/contracts/protocol.hpp"

namespace {

struct RenderCuesOptions {
  sot::app::DatasetOptions data;  ///< --dataroot, --version (a scene, not a split: --scene)
  std::string scene, masks = "oracle", camera = "CAM_FRONT", association = "nearest";
  std::string out_image, out_bev, colour = "camera";
  int sample = 0;
  std::optional<int> box;  // absent: the box with most cues inside
  double bev_half_m = 6.0;
};

const cv::Scalar kCameraColours[6] = {{0, 0, 255}, {0, 165, 255}, {0, 255, 255}, {0, 255, 0}, {255, 128, 0}, {255, 0, 255}};
// --colour association: inside 1.2x the own box green, behind it red, anything else (in front of
// it, off it, no own box) blue. --colour source: every cue blue (the paper's Fig. 1 b).
const cv::Scalar kInside{0, 170, 0}, kBehind{0, 0, 230}, kElsewhere{230, 90, 0}, kCue{230, 90, 0};

std::vector<cv::Scalar> cue_colours(const std::string& mode, const sot::contracts::Frame& f, const sot::contracts::Keyframe& k,
                                    const sot::cues::CueSet& set) {
  std::vector<cv::Scalar> out;
  if (mode == "association") {
    const sot::cues::CueFits fits = sot::cues::fit_cues(f, k, set);
    bool any_own_box = false;
    for (const auto& fit : fits.own) {
      out.push_back(fit.fit == sot::cues::CueFit::inside ? kInside : fit.fit == sot::cues::CueFit::behind ? kBehind : kElsewhere);
      any_own_box |= fit.fit != sot::cues::CueFit::unknown;
    }
    if (!set.cues.empty() && !any_own_box)  // mask files written by a segmentor that names no annotation
      std::cerr << "render-cues: warning: none of the " << set.cues.size()
                << " cues comes from a mask naming an annotation of the keyframe: all are drawn as 'cue elsewhere'\n";
  } else {
    // A cue read from a virtual-point file has no camera (-1): drawn as a plain cue.
    for (const auto& c : set.cues) out.push_back(mode == "source" || c.camera < 0 ? kCue : kCameraColours[c.camera % 6]);
  }
  return out;
}

// The legend of the colouring, bottom left.
void legend(cv::Mat& img, const std::string& mode, const cv::Scalar& raw, bool from_files) {
  std::vector<std::pair<std::string, cv::Scalar>> items = {{"raw points", raw}};
  if (mode == "association") {
    items.push_back({"cue inside 1.2x its own box", kInside});
    items.push_back({"cue behind its box", kBehind});
    items.push_back({"cue elsewhere", kElsewhere});
  } else if (mode == "source" || from_files) {
    items.push_back({from_files ? "virtual cues (from files: no camera)" : "virtual cues", kCue});
  } else {
    const auto& channels = sot::contracts::protocol_names().camera_channels;
    for (std::size_t c = 0; c < channels.size() && c < 6; ++c) items.push_back({"cue from " + channels[c], kCameraColours[c]});
  }
  int y = img.rows - 12 - 24 * static_cast<int>(items.size() - 1);
  for (const auto& [name, colour] : items) {
    cv::rectangle(img, {10, y - 14}, {26, y + 2}, colour, cv::FILLED);
    cv::putText(img, name, {34, y}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
    cv::putText(img, name, {34, y}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    y += 24;
  }
}

void write_image(const std::string& path, const cv::Mat& img) {
  std::string bytes;
  try {
    if (path.size() > 4 && path.substr(path.size() - 4) == ".jpg") {
      std::vector<unsigned char> jpg;
      if (!cv::imencode(".jpg", img, jpg)) throw std::runtime_error("JPEG encoding failed");
      bytes.assign(jpg.begin(), jpg.end());
    } else {
      bytes = sot::encode_png(img);
    }
  } catch (const std::runtime_error&) {
    throw sot::InputError(path, "", "image encoding failed");
  }
  sot::write_file_atomically(path, bytes);
  std::cout << "wrote " << path << "\n";
}

void run(const RenderCuesOptions& o, const sot::cues::VirtualPoints& points) {
  const auto d = sot::app::open_dataset(o.data);
  const auto keyframes = d.keyframes({o.scene});
  if (keyframes.empty()) throw sot::InputError("", "--scene", "no keyframes for scene '" + o.scene + "'");
  if (o.sample < 0 || o.sample >= static_cast<int>(keyframes.size()))
    throw sot::InputError("", "--sample", "scene has " + std::to_string(keyframes.size()) + " keyframes");
  const auto& k = keyframes[static_cast<std::size_t>(o.sample)];
  // Everything the command line asks for is checked before any work.
  if (!o.out_bev.empty() && k.boxes.empty()) throw sot::InputError("", "--box", "the keyframe has no annotations");
  if (o.box && (*o.box < 0 || *o.box >= static_cast<int>(k.boxes.size())))
    throw sot::InputError("", "--box", std::to_string(*o.box) + " is not an index of the keyframe's " + std::to_string(k.boxes.size()) + " boxes");
  for (const auto& [option, out] : {std::pair{"--image", &o.out_image}, std::pair{"--bev", &o.out_bev}})
    if (!out->empty()) sot::app::check_output_file(option, *out, {{"the dataset", o.data.dataroot}}, sot::app::OutputKind::image_of(*out));
  const sot::masks::MaskSource source = sot::masks::MaskSource::parse(o.masks);
  if (o.colour == "association")
    if (const std::string problem = sot::cues::own_box_problem(source); !problem.empty())
      throw sot::InputError("", "--colour association", problem);
  sot::contracts::Frame f = d.frame(k.keyframe, true);
  sot::cues::CueOverrides overrides;
  overrides.association = o.association;
  const sot::cues::CueConfig config = sot::cues::with_overrides({}, overrides, "command line");
  const sot::cues::CueSet set = sot::cues::keyframe_cues(f, {&d, k.keyframe}, source, points, config);
  std::cout << "keyframe " << k.sample_token.str() << ": " << set.masks.size() << " masks, " << set.cues.size() << " cues\n";
  const std::vector<cv::Scalar> colours = cue_colours(o.colour, f, k, set);

  if (!o.out_image.empty()) {
    const auto it = std::find_if(f.cameras.begin(), f.cameras.end(), [&](const auto& c) { return c.channel == o.camera; });
    if (it == f.cameras.end()) throw sot::InputError("", "--camera", "no keyframe image for " + o.camera);
    cv::Mat img = cv::imread(it->image_path, cv::IMREAD_COLOR);
    if (img.empty()) throw sot::InputError(it->image_path, "sample_data " + it->sample_data_token.str(), "cannot read the image");
    const auto cam = sot::contracts::CameraModel::of(f, *it, img.cols, img.rows);
    for (const auto& p : sot::cues::project_points(f.sensor_points.xyz, cam))
      cv::circle(img, {p.px, p.py}, 2, cv::Scalar(200, 200, 200), -1);
    for (std::size_t i = 0; i < set.cues.size(); ++i) {
      const Eigen::Vector3d uv = cam.project(set.cues[i].lidar_xyz);
      if (uv.z() > 0 && uv.x() >= 0 && uv.x() < img.cols && uv.y() >= 0 && uv.y() < img.rows)
        cv::circle(img, {static_cast<int>(uv.x()), static_cast<int>(uv.y())}, 2, colours[i], -1);
    }
    legend(img, o.colour, cv::Scalar(200, 200, 200), points.from_files());
    write_image(o.out_image, img);
  }
  if (!o.out_bev.empty()) {
    if (k.boxes.empty()) throw sot::InputError("", "--box", "the keyframe has no annotations");
    // Default box: the one with most cues inside (1.2x).
    std::size_t b = 0;
    if (o.box) {
      b = static_cast<std::size_t>(*o.box);  // checked above
    } else {
      const Eigen::Matrix3Xd xyz = set.global_xyz();
      int best = -1;
      for (std::size_t i = 0; i < k.boxes.size(); ++i) {
        const int n = sot::count_points_in_box(k.boxes[i].box, xyz, 1.2);
        if (n > best) best = n, b = i;
      }
    }
    const sot::Box& box = k.boxes[b].box;
    const int size = 800;
    const double scale = size / (2 * o.bev_half_m);
    cv::Mat img(size, size, CV_8UC3, cv::Scalar(255, 255, 255));
    // Box frame: x (length) right, y up.
    const auto to_px = [&](const Eigen::Vector3d& global) {
      const Eigen::Vector3d l = box.to_local(global);
      return cv::Point(static_cast<int>(size / 2 + l.x() * scale), static_cast<int>(size / 2 - l.y() * scale));
    };
    for (Eigen::Index i = 0; i < f.points.size(); ++i) cv::circle(img, to_px(f.points.xyz.col(i)), 2, cv::Scalar(60, 60, 60), -1);
    for (std::size_t i = 0; i < set.cues.size(); ++i) cv::circle(img, to_px(set.cues[i].global_xyz), 2, colours[i], -1);
    const auto corners = box.corners();
    for (int i = 0; i < 4; ++i) cv::line(img, to_px(corners[static_cast<std::size_t>(i)]), to_px(corners[static_cast<std::size_t>((i + 1) % 4)]), cv::Scalar(0, 0, 0), 2);
    cv::putText(img, k.boxes[b].category + " " + k.boxes[b].token.str().substr(0, 8), {10, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 2);
    legend(img, o.colour, cv::Scalar(60, 60, 60), points.from_files());
    write_image(o.out_bev, img);
  }
}

const sot::cli::Command kRenderCues{
    "render-cues", "Draw one keyframe's raw points and virtual cues over a camera image and in a bird's-eye view",
    [](CLI::App& sub) {
      auto o = std::make_shared<RenderCuesOptions>();
      sot::cli::add_dataroot_options(sub, o->data);
      sub.add_option("--scene", o->scene, "scene name")->required();
      sub.add_option("--sample", o->sample, "keyframe index in the scene")->capture_default_str();
      sub.add_option("--masks", o->masks, "mask source: files, files@WxH, oracle, coco:FILE or png:DIR")->capture_default_str();
      sub.add_option("--association", o->association, "depth association")->capture_default_str();
      sub.add_option("--camera", o->camera, "camera of --image")->capture_default_str();
      sub.add_option("--colour", o->colour,
                     "colour of the cues: camera (the camera they came from), association (inside their own object's 1.2x box / "
                     "behind it / elsewhere; needs masks naming their annotation) or source (raw grey, cues blue)")
          ->capture_default_str()
          ->check(CLI::IsMember({"camera", "association", "source"}));
      sub.add_option("--image", o->out_image, "write the camera image with raw points (grey) and cues (coloured as --colour says)");
      sub.add_option("--bev", o->out_bev, "write a bird's-eye view around --box (default: the box with most cues)");
      sub.add_option("--box", o->box, "annotation index in the keyframe for --bev");
      sot::cli::check_finite_range(
          sub.add_option("--bev-half-m", o->bev_half_m, "half width of the bird's-eye view [m]")->capture_default_str(), 1.0, 200.0);
      auto points = std::make_shared<sot::cli::VirtualPointsOptions>();
      sot::cli::add_virtual_points_options(sub, *points);
      sub.callback([o, points, &sub] { run(*o, sot::cli::checked_virtual_points(sub, *points, {"--masks", "--association"})); });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_render_cues() { return kRenderCues; }
