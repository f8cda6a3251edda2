// Catalogue cases: the command line: out-of-range numbers, bad bucket edges, unknown commands and
// options. Every usage error is one line and exit code 2.
#include "tests/cli/catalogue.hpp"

namespace sot::catalogue {
namespace {

// Options are checked before the dataset is opened, so no dataset is needed.
const std::string kEval = "eval --dataroot {dir}/none --version v --predictions {dir}/p.jsonl --out {dir}/out";

const AddCases kOptions({
    // --threads everywhere, 0 = all cores, at most 1024.
    {"EvalThreadsTooLarge", "", {}, kEval + " --threads 65537", 2, "--threads: Value 65537 not in range"},
    {"EvalThreadsNegative", "", {}, kEval + " --threads -1", 2, "--threads"},
    {"TrackletsThreadsTooLarge", "", {}, "tracklets --dataroot {dir} --threads 1025", 2, "--threads: Value 1025 not in range 0 to 1024"},
    {"GenerateThreadsTooLarge", "", {}, "generate --preset tiny --out {dir}/g --threads 100000", 2, "--threads"},
    {"ThreadsNotANumber", "", {}, "tracklets --dataroot {dir} --threads many", 2, "--threads"},
    // Bucket edges.
    {"RangeEdgesNan", "", {}, kEval + " --range-edges nan", 2, "--range-edges value 1: is not a finite number"},
    {"RangeEdgesInfinite", "", {}, kEval + " --range-edges 10,inf", 2, "--range-edges"},
    {"RangeEdgesUnsorted", "", {}, kEval + " --range-edges 30,10", 2, "--range-edges value 2: edges must increase strictly"},
    {"RangeEdgesRepeated", "", {}, kEval + " --range-edges 10,10", 2, "edges must increase strictly"},
    {"RangeEdgesNegative", "", {}, kEval + " --range-edges -5,10", 2, "--range-edges value 1: -5 is out of range"},
    {"DensityEdgesNegative", "", {}, kEval + " --density-edges -5,10", 2, "--density-edges value 1: -5 is out of range"},
    {"DensityEdgesUnsorted", "", {}, kEval + " --density-edges 300,50", 2, "--density-edges value 2: edges must increase strictly"},
    // The static threshold of the motion breakdown and the drift diagnostics.
    {"StaticThresholdZero", "", {}, kEval + " --static-threshold 0", 2, "--static-threshold: 0 is out of range"},
    {"StaticThresholdNan", "", {}, kEval + " --static-threshold nan", 2, "--static-threshold: is not a finite number"},
    {"StaticThresholdHuge", "", {}, kEval + " --static-threshold 1e300", 2, "--static-threshold"},
    {"StaticThresholdNotANumber", "", {}, kEval + " --static-threshold half", 2, "--static-threshold"},
    // Seeds outside 0..2^64-1 are rejected instead of wrapping.
    {"SeedNegative", "", {}, "generate --preset tiny --out {dir}/g --seed -1", 2, "\"-1\" is not an integer from 0 to"},
    {"SeedTooLarge", "", {}, "generate --preset tiny --out {dir}/g --seed 18446744073709551616", 2,
     "\"18446744073709551616\" is not an integer"},
    {"SeedNotANumber", "", {}, "generate --preset tiny --out {dir}/g --seed 12abc", 2, "--seed"},
    // Unknown commands are named; usage errors exit 2.
    {"UnknownCommand", "", {}, "nosuch", 2, "unknown command \"nosuch\" (commands: cache, config-defaults, "},
    {"UnknownCommandWithHelp", "", {}, "nosuch --help", 2, "unknown command \"nosuch\""},
    {"NoCommand", "", {}, "", 2, "sotbench: error: "},
    {"MissingRequiredOption", "", {}, "tracklets", 2, "--dataroot is required"},
    {"UnknownOption", "", {}, "tracklets --dataroot {dir} --bogus", 2, "--bogus"},
    {"LongUnknownOptionIsCut", "", {}, "tracklets --dataroot {dir} --" + std::string(5000, 'x'), 2, "bytes)"},
    {"EvalOutEmpty", "", {}, "eval --dataroot {dir} --predictions {dir}/p.jsonl --out ''", 2, "--out: empty value"},
    {"GenerateOutEmpty", "", {}, "generate --preset tiny --out ''", 2, "--out: empty value"},
    {"HelpStillWorks", "", {}, "eval --help", 0, "--predictions", false},
});

}  // namespace
}  // namespace sot::catalogue
