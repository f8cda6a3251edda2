#pragma once
// The short summary `sotbench eval`, `run` and `merge` print on stdout: the fingerprint, the
// engine's notes, then each run's Success / Precision per category and the Mean.
#include <ostream>

#include "eval/evaluate.hpp"
#include "eval/report.hpp"

namespace sot::app {

void print_eval_summary(std::ostream& out, const eval::EvalResult& result, const eval::ReportOptions& report);

}  // namespace sot::app
