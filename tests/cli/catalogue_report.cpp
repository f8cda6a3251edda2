// Catalogue cases: the report settings: `sotbench eval --floors --paper-table
// --paper-name`, the experiment config's `report` block and a tracker's `variants`. Every bad value
// is one error line naming the option or the key path, exit code 2, before any dataset is read.
#include <string>

#include "tests/cli/catalogue.hpp"

namespace sot::catalogue {
namespace {

// Options are checked before the dataset is opened, so no dataset is needed.
const std::string kReportEval = "eval --dataroot {dir}/none --version v --predictions {dir}/p.jsonl --out {dir}/out";
const std::string kReportRun = "run --config {dir}/e.json --out {dir}/out";

const AddCases kReportCases({
    {"EvalPaperTableUnknown", "", {}, kReportEval + " --paper-table table2", 2,
     "--paper-table: unknown paper table \"table2\" (table1, table3 or table6)"},
    {"EvalPaperTableEmpty", "", {}, kReportEval + " --paper-table ''", 2, "--paper-table: empty value"},
    {"EvalPaperTableHuge", "", {}, kReportEval + " --paper-table " + std::string(100000, 't'), 2, "--paper-table: unknown paper table"},
    {"EvalPaperNameUnknownRow", "", {}, kReportEval + " --paper-name mine=M3Track", 2, "--paper-name mine: no row \"M3Track\" in the paper's table1"},
    {"EvalPaperNameNotInChosenTable", "", {}, kReportEval + " --paper-table table6 --paper-name mine=MVCTrack", 2,
     "--paper-name mine: no row \"MVCTrack\" in the paper's table6"},
    {"EvalPaperNameMalformed", "", {}, kReportEval + " --paper-name mine", 2, "--paper-name: expected TRACKER=PAPER_ROW"},
    {"EvalPaperNameEmptyRow", "", {}, kReportEval + " --paper-name mine=", 2, "--paper-name: expected TRACKER=PAPER_ROW"},
    {"EvalFloorsTakesNoValue", "", {}, kReportEval + " --floors=maybe", 2, "--floors"},
    {"EvalFloorsReservedRunName", "handmade",
     [](const Workspace& w) {
       w.gt_predictions("p.jsonl");
       w.replace_text(w.dir / "p.jsonl", "\"tracker\":\"GT\"", "\"tracker\":\"floor: first box kept\"");
     },
     "eval --dataroot {root} --version {version} --predictions {dir}/p.jsonl --out {dir}/out --floors", 2,
     "this name is reserved for a floor row"},
    {"RunReportNotAnObject", "tiny", kalman_experiment(R"({"report": 3})"), kReportRun, 2, "report"},
    {"RunReportUnknownKey", "tiny", kalman_experiment(R"({"report": {"flors": true}})"), kReportRun, 2,
     "report.flors: unknown key 'flors' (did you mean 'floors'?)"},
    {"RunReportFloorsWrongType", "tiny", kalman_experiment(R"({"report": {"floors": "yes"}})"), kReportRun, 2, "report.floors"},
    {"RunReportPaperNotABool", "tiny", kalman_experiment(R"({"report": {"paper": "yes"}})"), kReportRun, 2, "report.paper"},
    {"RunReportPaperTableUnknown", "tiny", kalman_experiment(R"({"report": {"paper_table": "table9"}})"), kReportRun, 2, "report.paper_table"},
    {"RunReportTitleWrongType", "tiny", kalman_experiment(R"({"report": {"title": 7}})"), kReportRun, 2, "report.title"},
    {"RunReportPaperNamesNotAnObject", "tiny", kalman_experiment(R"({"report": {"paper_names": ["kalman"]}})"), kReportRun, 2, "report.paper_names"},
    {"RunReportPaperNameUnknownRun", "tiny", kalman_experiment(R"({"report": {"paper_names": {"kalman/cues-on": "M2Track"}}})"), kReportRun, 2,
     "report.paper_names.kalman/cues-on: names no run of this config (tracker label or tracker/variant labels: kalman, "
     "kalman/cues-off)"},
    {"RunReportPaperNameUnknownRow", "tiny", kalman_experiment(R"({"report": {"paper_names": {"kalman": "M3Track"}}})"), kReportRun, 2,
     "report.paper_names.kalman: no row \"M3Track\" in the paper's table1"},
    {"RunReportPaperNameEmptyRow", "tiny", kalman_experiment(R"({"report": {"paper_names": {"kalman": ""}}})"), kReportRun, 2,
     "report.paper_names.kalman"},
    {"RunReportPaperNameWrongType", "tiny", kalman_experiment(R"({"report": {"paper_names": {"kalman": 3}}})"), kReportRun, 2,
     "report.paper_names.kalman"},
    {"RunTrackerRunsWithUnknown", "tiny", kalman_experiment(R"({"trackers": [{"name": "kalman", "runs_with": ["cues-of"]}]})"), kReportRun, 2,
     "trackers[0].runs_with[0]: no variant \"cues-of\" in this config (variants: cues-off)"},
    {"RunTrackerRunsWithTwice", "tiny", kalman_experiment(R"({"trackers": [{"name": "kalman", "runs_with": ["cues-off", "cues-off"]}]})"), kReportRun, 2,
     "trackers[0].runs_with[1]: variant \"cues-off\" listed twice"},
    {"RunTrackerRunsWithWrongType", "tiny", kalman_experiment(R"({"trackers": [{"name": "kalman", "runs_with": "cues-off"}]})"), kReportRun, 2,
     "trackers[0].runs_with"},
    {"RunTrackerRunsWithHugeLabel", "tiny",
     [](const Workspace& w) {
       kalman_experiment("{}")(w);
       nlohmann::json j = {{"dataset", {{"dataroot", w.root.string()}, {"version", w.version}}},
                           {"trackers", {{{"name", "kalman"}, {"runs_with", {std::string(1 << 20, 'v')}}}}}};
       w.write(w.dir / "e.json", j.dump());
     },
     kReportRun, 2, "trackers[0].runs_with[0]: no variant"},
});

}  // namespace
}  // namespace sot::catalogue
