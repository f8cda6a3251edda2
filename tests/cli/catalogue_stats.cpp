// Catalogue cases: `sotbench stats`, `sotbench cue-quality` and render-cues' --colour: absurd option
// values, unusable paths, empty, malformed and wrong-typed configuration files are one error line
// with exit code 2 (the rule for every command).
#include <fstream>

#include "tests/cli/catalogue.hpp"

namespace sot::catalogue {
namespace {

const std::string kStats = "stats --dataroot {root} --version {version} --split all";
const std::string kQuality = "cue-quality --dataroot {root} --version {version} --split all";

const AddCases kStatsCases({
    {"StatsNoDataroot", "", {}, "stats --version v1.0-synth-tiny", 2, "--dataroot is required"},
    {"StatsUnknownMaskSource", "tiny", {}, kStats + " --cues default --masks nosuch", 2, "--masks: expected files, files@WxH, oracle, coco:FILE or png:DIR, got \"nosuch\""},
    {"StatsUnknownSplit", "tiny", {}, "stats --dataroot {root} --version {version} --split nosuch", 2, "--split: unknown split \"nosuch\""},
    // the one scene selection of every command: the option is named, not the dataset's scene.json
    {"StatsUnknownScene", "tiny", {}, "stats --dataroot {root} --version {version} --scenes scene-0003 --scenes scene-9999", 2,
     "--scenes: scene \"scene-9999\" is not in the dataset \"{root}/{version}/scene.json\""},
    {"CuesUnknownScene", "tiny", {}, "cues --dataroot {root} --version {version} --scenes scene-9999", 2, "--scenes: scene \"scene-9999\" is not in"},
    {"CueQualityUnknownSplit", "tiny", {}, "cue-quality --dataroot {root} --version {version} --split vall --masks oracle", 2,
     "--split: unknown split \"vall\""},
    {"StatsThreadsTooLarge", "tiny", {}, kStats + " --threads 5000", 2, "--threads: Value 5000 not in range 0 to 1024"},
    {"StatsThreadsText", "tiny", {}, kStats + " --threads many", 2, "--threads"},
    {"StatsCuesConfigMissing", "tiny", {}, kStats + " --cues {dir}/none.json", 2, "{dir}/none.json"},
    {"StatsCuesConfigIsADirectory", "tiny", {}, kStats + " --cues {dir}", 2, "is a directory"},
    {"StatsCuesConfigEmpty", "tiny", [](const Workspace& w) { w.write(w.dir / "c.json", ""); }, kStats + " --cues {dir}/c.json", 2,
     "{dir}/c.json"},
    {"StatsCuesConfigMalformed", "tiny", [](const Workspace& w) { w.write(w.dir / "c.json", "{\"lambda\": 12,"); },
     kStats + " --cues {dir}/c.json", 2, "malformed JSON"},
    {"StatsCuesConfigHuge", "tiny", [](const Workspace& w) { w.write(w.dir / "c.json", "{\"lambda\": " + std::string(3'000'000, '9') + "}"); },
     kStats + " --cues {dir}/c.json", 2, "is outside the range of a double"},
    {"StatsCuesConfigHugeToken", "tiny",
     [](const Workspace& w) { w.write(w.dir / "c.json", "{\"lambda\": t" + std::string(3'000'000, 'x') + "}"); },
     kStats + " --cues {dir}/c.json", 2, "malformed JSON"},
    {"StatsCuesConfigWrongType", "tiny", [](const Workspace& w) { w.write(w.dir / "c.json", "{\"lambda\": \"many\"}"); },
     kStats + " --cues {dir}/c.json", 2, "lambda: wrong type"},
    {"StatsCuesConfigUnknownKey", "tiny", [](const Workspace& w) { w.write(w.dir / "c.json", "{\"lambdaa\": 12}"); },
     kStats + " --cues {dir}/c.json", 2, "unknown key 'lambdaa'"},
    {"StatsCuesConfigLambdaAbsurd", "tiny", [](const Workspace& w) { w.write(w.dir / "c.json", "{\"lambda\": 1e300}"); },
     kStats + " --cues {dir}/c.json", 2, "lambda"},
    {"StatsPngIsADirectory", "tiny", {}, kStats + " --png {dir}", 2, "cannot write the output file: is a directory"},
    {"StatsPngEmpty", "tiny", {}, kStats + " --png ''", 2, "--png: empty value"},
    {"StatsJsonIsADirectory", "tiny", {}, kStats + " --json {dir}", 2, "cannot write the output file: is a directory"},
    {"StatsJsonEmpty", "tiny", {}, kStats + " --json ''", 2, "--json: empty value"},
    {"StatsMaskFileTruncated", "tiny",
     [](const Workspace& w) {
       for (const auto& e : fs::directory_iterator(w.root / "masks" / "CAM_FRONT")) {
         w.write(e.path(), "{\"width\": 1600, \"height\": 9");
         break;
       }
     },
     kStats + " --cues default", 2, "masks/CAM_FRONT/"},
    {"StatsMaskAnnotationNotAToken", "tiny",
     [](const Workspace& w) {
       for (const auto& e : fs::directory_iterator(w.root / "masks" / "CAM_FRONT")) {
         nlohmann::json j = nlohmann::json::parse(std::ifstream(e.path()));
         if (j["instances"].empty()) continue;
         j["instances"][0]["annotation"] = "not-a-token";
         w.write(e.path(), j.dump());
         break;
       }
     },
     kStats + " --cues default", 2, "instances[0].annotation: not a sample_annotation token (32 hex digits): \"not-a-token\""},
    {"CueQualityUnknownAssociation", "tiny", {}, kQuality + " --associations nearest nope", 2,
     "association: \"nope\" is not one of: nearest, median, front, robust"},
    {"CueQualityUnknownMaskSource", "tiny", {}, kQuality + " --masks files nosuch", 2, "--masks: expected files, files@WxH, oracle, coco:FILE or png:DIR, got \"nosuch\""},
    {"CueQualityJsonIsADirectory", "tiny", {}, kQuality + " --json {dir}", 2, "cannot write the output file: is a directory"},
    {"CueQualityJsonEmpty", "tiny", {}, kQuality + " --json ''", 2, "--json: empty value"},
    {"CueQualityThreadsNegative", "tiny", {}, kQuality + " --threads -1", 2, "--threads"},
    {"CueQualityConfigIsADirectory", "tiny", {}, kQuality + " --config {dir}", 2, "is a directory"},
    {"RenderCuesUnknownColour", "tiny", {},
     "render-cues --dataroot {root} --version {version} --scene scene-0003 --masks oracle --bev {dir}/b.png --colour nope", 2,
     "--colour: nope not in {camera,association,source}"},
});

}  // namespace
}  // namespace sot::catalogue
