// Catalogue cases: inconsistent or hostile nuScenes tables. Each is rejected by `sotbench
// tracklets` before any tracklet is built, with the table file, the record token and the field.
#include <gtest/gtest.h>

#include "tests/cli/catalogue.hpp"

namespace sot::catalogue {
namespace {

const std::string kTracklets = "tracklets --dataroot {root} --version {version} --split all";

/// Index of the first instance whose chain has at least `n` annotations (tiny has many).
std::size_t instance_with_chain(const Workspace& w, int n) {
  const auto inst = w.table("instance");
  for (std::size_t i = 0; i < inst.size(); ++i)
    if (inst[i]["nbr_annotations"].get<int>() >= n) return i;
  ADD_FAILURE() << "no instance with " << n << " annotations";
  return 0;
}

/// Index in sample_annotation of the record with this token.
std::size_t annotation_index(const nlohmann::json& anns, const std::string& token) {
  for (std::size_t i = 0; i < anns.size(); ++i)
    if (anns[i]["token"] == token) return i;
  ADD_FAILURE() << "no annotation " << token;
  return 0;
}

/// The instance and annotation tables, the first instance whose chain has at least `n`
/// annotations, and the indices of its first two annotations in sample_annotation.
struct Chain {
  nlohmann::json inst, anns;
  std::size_t i = 0, first = 0, second = 0;
};
Chain chain_of(const Workspace& w, int n) {
  Chain c{w.table("instance"), w.table("sample_annotation")};
  c.i = instance_with_chain(w, n);
  c.first = annotation_index(c.anns, c.inst[c.i]["first_annotation_token"]);
  c.second = annotation_index(c.anns, c.anns[c.first]["next"]);
  return c;
}

const AddCases kTables({
    // Instance chains: two instances' first_annotation_token swapped (tiny, seed 1).
    {"FirstAnnotationOfAnotherInstance", "tiny",
     [](const Workspace& w) {
       auto inst = w.table("instance");
       std::swap(inst[0]["first_annotation_token"], inst[1]["first_annotation_token"]);
       w.set_table("instance", inst);
     },
     kTracklets, 2, "instance.json: token {...}field \"first_annotation_token\": the annotation chain runs into another instance"},
    {"NextIntoAnotherInstance", "tiny",
     [](const Workspace& w) {
       // A consistent-looking splice: the last annotation of instance i continues into instance j.
       auto inst = w.table("instance");
       auto anns = w.table("sample_annotation");
       const std::size_t i = instance_with_chain(w, 2);
       const std::size_t j = i + 1;
       const std::size_t last = annotation_index(anns, inst[i]["last_annotation_token"]);
       const std::size_t other = annotation_index(anns, inst[j]["first_annotation_token"]);
       anns[last]["next"] = anns[other]["token"];
       anns[other]["prev"] = anns[last]["token"];
       w.set_table("sample_annotation", anns);
     },
     kTracklets, 2, "the annotation chain runs into another instance: the next of annotation"},
    {"PrevContradictsNext", "tiny",
     [](const Workspace& w) {
       Chain c = chain_of(w, 3);
       const std::size_t third = annotation_index(c.anns, c.anns[c.second]["next"]);
       c.anns[third]["prev"] = c.anns[c.first]["token"];  // first.next is second
       w.set_table("sample_annotation", c.anns);
     },
     kTracklets, 2, "instead of this record"},
    {"WrongNbrAnnotations", "tiny",
     [](const Workspace& w) {
       auto inst = w.table("instance");
       inst[3]["nbr_annotations"] = inst[3]["nbr_annotations"].get<int>() + 1;
       w.set_table("instance", inst);
     },
     kTracklets, 2, "field \"nbr_annotations\": is "},
    {"WrongLastAnnotation", "tiny",
     [](const Workspace& w) {
       auto inst = w.table("instance");
       const std::size_t i = instance_with_chain(w, 2);
       inst[i]["last_annotation_token"] = inst[i]["first_annotation_token"];
       w.set_table("instance", inst);
     },
     kTracklets, 2, "field \"last_annotation_token\": is "},
    {"TwoAnnotationsOfOneInstanceOnOneSample", "tiny",
     [](const Workspace& w) {
       Chain c = chain_of(w, 2);
       c.anns[c.second]["sample_token"] = c.anns[c.first]["sample_token"];
       w.set_table("sample_annotation", c.anns);
     },
     kTracklets, 2, "two annotations of this instance on sample "},
    {"AnnotationNotOnItsInstanceChain", "tiny",
     [](const Workspace& w) {
       // Cut the chain after its first annotation (and fix the counts): the rest is orphaned.
       Chain c = chain_of(w, 2);
       c.anns[c.first]["next"] = "";
       c.anns[c.second]["prev"] = "";
       c.inst[c.i]["nbr_annotations"] = 1;
       c.inst[c.i]["last_annotation_token"] = c.anns[c.first]["token"];
       w.set_table("sample_annotation", c.anns);
       w.set_table("instance", c.inst);
     },
     kTracklets, 2, "names this instance but is not on its chain"},
    {"NegativeNumLidarPts", "tiny", [](const Workspace& w) { w.set_field("sample_annotation", 5, "num_lidar_pts", -3); },
     kTracklets, 2, "field \"num_lidar_pts\": negative count -3"},
    {"NegativeNbrSamples", "tiny", [](const Workspace& w) { w.set_field("scene", 0, "nbr_samples", -1); }, kTracklets, 2,
     "scene.json: token "},
    {"WrongNbrSamples", "tiny",
     [](const Workspace& w) {
       auto scenes = w.table("scene");
       scenes[1]["nbr_samples"] = scenes[1]["nbr_samples"].get<int>() - 1;
       w.set_table("scene", scenes);
     },
     kTracklets, 2, "field \"nbr_samples\": is 9 but the chain holds 10 samples"},
    {"SampleSceneTokenDisagreesWithChain", "tiny",
     [](const Workspace& w) {
       const auto scenes = w.table("scene");
       auto samples = w.table("sample");
       for (auto& s : samples) {
         if (s["token"] == scenes[0]["last_sample_token"]) s["scene_token"] = scenes[1]["token"];
       }
       w.set_table("sample", samples);
     },
     kTracklets, 2, "the sample chain runs into sample "},
    {"DuplicateSceneName", "tiny",
     [](const Workspace& w) {
       auto scenes = w.table("scene");
       scenes[1]["name"] = scenes[0]["name"];
       w.set_table("scene", scenes);
     },
     kTracklets, 2, "field \"name\": duplicate name"},
    {"DuplicateCategoryName", "tiny",
     [](const Workspace& w) {
       auto cats = w.table("category");
       cats[1]["name"] = cats[0]["name"];
       w.set_table("category", cats);
     },
     kTracklets, 2, "category.json: token "},
    {"FilenameClimbsOutOfDataroot", "tiny",
     [](const Workspace& w) { w.set_field("sample_data", 0, "filename", "../../../../etc/passwd"); }, kTracklets, 2,
     "field \"filename\": \"../../../../etc/passwd\" climbs out of the dataroot"},
    {"FilenameAbsolute", "tiny", [](const Workspace& w) { w.set_field("sample_data", 0, "filename", "/etc/passwd"); },
     kTracklets, 2, "\"/etc/passwd\" is absolute"},
    {"EmptyAttributeTableWhileAnnotationsNameAttributes", "tiny",
     [](const Workspace& w) { w.set_table("attribute", nlohmann::json::array()); }, kTracklets, 2,
     "(attribute.json is missing or empty)"},
    // Every rotation is checked at load time, naming table, token and field.
    {"EgoPoseRotationNotUnit", "tiny",
     [](const Workspace& w) { w.set_field("ego_pose", 2, "rotation", {1.01, 0, 0, 0}); }, kTracklets, 2,
     "ego_pose.json: token {...}field \"rotation\": rotation quaternion has norm 1.010000, expected 1"},
    {"CalibratedSensorRotationZero", "tiny",
     [](const Workspace& w) { w.set_field("calibrated_sensor", 0, "rotation", {0, 0, 0, 0}); }, kTracklets, 2,
     "calibrated_sensor.json: token "},
    {"AnnotationRotationNotUnit", "tiny",
     [](const Workspace& w) { w.set_field("sample_annotation", 0, "rotation", {0.5, 0, 0, 0}); }, kTracklets, 2,
     "sample_annotation.json: token "},
    // Hygiene of the messages.
    {"AllZeroToken", "tiny", [](const Workspace& w) { w.set_field("sample", 0, "token", std::string(32, '0')); },
     kTracklets, 2, "the all-zero token is reserved"},
    {"TenMegabyteTokenIsCut", "tiny",
     [](const Workspace& w) { w.set_field("sample", 0, "next", std::string(10'000'000, 'a')); }, kTracklets, 2,
     "...\" (10000000 bytes)"},
    {"TrackletErrorNamesTableWithPath", "tiny",
     [](const Workspace& w) {
       // No LIDAR_TOP keyframe for one sample: found while the tracklets are built.
       auto data = w.table("sample_data");
       for (auto& d : data) {
         if (d["is_key_frame"] == true && d["filename"].get<std::string>().find("LIDAR_TOP") != std::string::npos) {
           d["is_key_frame"] = false;
           break;
         }
       }
       w.set_table("sample_data", data);
     },
     kTracklets, 2, "{root}/{version}/sample_data.json: sample "},
});

}  // namespace
}  // namespace sot::catalogue
