// Catalogue cases: output locations: `generate` refuses a non-empty folder unless --replace,
// checks before any work, and `eval` replaces only a report folder.
#include "tests/cli/catalogue.hpp"

namespace sot::catalogue {
namespace {

const AddCases kOutputs({
    {"GenerateIntoNonEmptyFolder", "",
     [](const Workspace& w) { w.write(w.dir / "g" / "notes.txt", "mine\n"); },
     "generate --preset tiny --no-images --out {dir}/g", 2,
     "{dir}/g: folder is not empty (it holds \"notes.txt\"); pass --replace to replace it whole"},
    {"GenerateVersionFolderIsAFile", "",
     [](const Workspace& w) { w.write(w.dir / "g" / "v1.0-synth-tiny", "x"); },
     "generate --preset tiny --no-images --out {dir}/g", 2, "folder is not empty"},
    {"GenerateOutIsAFile", "", [](const Workspace& w) { w.write(w.dir / "g", "x"); },
     "generate --preset tiny --no-images --out {dir}/g", 2, "{dir}/g: exists and is not a folder"},
    {"GenerateReplaceReplacesWhole", "",
     [](const Workspace& w) { w.write(w.dir / "g" / "v1.0-synth-tiny", "x"); },
     "generate --preset tiny --no-images --replace --out {dir}/g >/dev/null && test -d {dir}/g/v1.0-synth-tiny && echo REPLACED && "
     "test -z \"$(ls {dir} | grep partial)\" && echo NO-STAGING-LEFT",
     0, "REPLACED\nNO-STAGING-LEFT", false},
    {"EvalOutHoldsOtherFiles", "tiny",
     [](const Workspace& w) {
       w.gt_predictions("gt.jsonl");
       w.write(w.dir / "out" / "thesis.tex", "mine\n");
     },
     "eval --dataroot {root} --version {version} --split all --categories all --predictions {dir}/gt.jsonl --out {dir}/out", 2,
     "{dir}/out: folder is not empty (it holds \"thesis.tex\"); only a folder of earlier report files is replaced"},
});

}  // namespace
}  // namespace sot::catalogue
