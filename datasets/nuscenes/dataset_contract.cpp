// nuScenes as the dataset contract (src/contracts/dataset.hpp): a keyframe is a sample, its handle
// the sample's index; the tracklets are the protocol's (tracklets.hpp), the frames and boxes the
// one keyframe builder's (keyframes.hpp, frames.hpp).
#include "datasets/nuscenes/dataset.hpp"

#include "datasets/nuscenes/frames.hpp"
#include "datasets/nuscenes/keyframes.hpp"
#include "datasets/nuscenes/protocol_data.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/core/error.hpp"

namespace sot::nuscenes {

namespace {

Index sample_of_keyframe(const Dataset& d, std::size_t keyframe) {
  if (keyframe >= d.tables().sample.size())
    throw InputError(d.table_path("sample"), "keyframe " + std::to_string(keyframe),
                     "not a sample of the dataset (it has " + std::to_string(d.tables().sample.size()) + ")");
  return static_cast<Index>(keyframe);
}

}  // namespace

contracts::TrackletSet Dataset::tracklets(const contracts::Selection& selection) const {
  return build_tracklets(*this, {selection.split, selection.scene_names}, selection.categories);
}

std::vector<contracts::Keyframe> Dataset::keyframes(const std::vector<std::string>& scene_names) const {
  return sample_keyframes(*this, scene_names);
}

contracts::Frame Dataset::frame(std::size_t keyframe, bool points) const {
  return make_frame(*this, sample_keyframe(*this, sample_of_keyframe(*this, keyframe)), {.load_points = points});
}

std::vector<contracts::AnnotatedBox> Dataset::annotations(std::size_t keyframe) const {
  return annotated_keyframe(*this, sample_of_keyframe(*this, keyframe)).boxes;
}

std::string Dataset::mask_label(const std::string& category) const { return taxonomy().segmentor_class(category); }

std::size_t Dataset::keyframe_of(const Token& sample_token) const {
  const auto& samples = tables().sample;
  for (std::size_t s = 0; s < samples.size(); ++s)
    if (samples[s].token == sample_token) return s;
  throw InputError(table_path("sample"), sample_token.str(), "no sample with this token");
}

contracts::ImageSize Dataset::smallest_camera_image() const {
  contracts::ImageSize smallest;
  for (const auto& sd : tables().sample_data)
    if (sd.width > 0 && (smallest.width == 0 || sd.width * sd.height < smallest.width * smallest.height)) smallest = {sd.width, sd.height};
  return smallest;
}

}  // namespace sot::nuscenes
