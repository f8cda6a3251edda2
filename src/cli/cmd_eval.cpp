// `sotbench eval`: scores saved predictions against the nuScenes ground truth (OPE Success /
// Precision, PROTOCOL section 3) and writes the reports (eval/README.md).
#include <memory>

#include "src/contracts/protocol.hpp"
#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/app/dataset_options.hpp"
#include "src/app/eval_command.hpp"
#include "src/app/options.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace {

const sot::cli::Command kEval{
    "eval", "Score saved predictions (OPE Success / Precision) and write Markdown, LaTeX, CSV, JSON and PNG reports",
    [](CLI::App& sub) {
      auto o = std::make_shared<sot::app::EvalRequest>();
      o->data.categories = sot::contracts::protocol_names().table1_categories;
      sot::cli::add_dataset_options(sub, o->data);
      sub.add_option("--predictions", o->predictions, "predictions file (.jsonl or .csv; repeatable)")->required();
      sub.add_option("--out", o->out, "folder for the report files (replaced whole; new, empty or earlier reports only)")
          ->capture_default_str();
      sub.add_option("--overlap", o->overlap, "overlap: reference ([cz-h, cz]), centred ([cz-h/2, cz+h/2]) or bev")
          ->capture_default_str();
      sub.add_option("--error", o->error, "error: 3d or bev centre distance")->capture_default_str();
      // The settings' checks and defaults are their schema's (src/contracts/eval_settings.hpp).
      sub.add_option("--range-edges", o->breakdowns.range_edges, "initial-range bucket edges [m]")->capture_default_str()->delimiter(',');
      sub.add_option("--density-edges", o->breakdowns.density_edges, "GT-box point bucket edges: < e1, e1-e2, > e2 ...")
          ->capture_default_str()
          ->delimiter(',');
      sub.add_option("--static-threshold", o->breakdowns.static_threshold_m,
                     "[m] a tracklet is static when every GT centre stays this close to its first (motion breakdown, drift)")
          ->capture_default_str();
      sub.add_option("--by-var", o->breakdowns.variables, "break down by this experiment variable (repeatable; default: every one)");
      sub.add_flag("--paper", o->report.paper, "show the paper's numbers and the difference");
      auto paper_names = std::make_shared<std::vector<std::string>>();
      sub.add_option("--paper-name", *paper_names,
                     "TRACKER=PAPER_ROW or TRACKER/VARIANT=PAPER_ROW: match a tracker (or one run) to a paper row (repeatable)");
      sub.add_option("--paper-table", o->report.paper_table, "paper table the main table is compared with: table1, table3 or table6")
          ->capture_default_str();
      sub.add_flag("--floors", o->report.floors, "add the floor rows: first box kept, constant-velocity oracle of GT boxes 0 and 1");
      sub.add_option("--tracker", o->default_tracker, "tracker name for records without one (default: the file's stem)");
      sub.add_flag("--allow-missing", o->allow_missing, "count missing frames as overlap 0 / error infinity");
      sub.add_flag("--no-plots", o->no_plots, "do not write the PNG plots");
      sub.add_flag("--json-tracklets", o->json_tracklets,
                   "also put the per-tracklet scores (tracklets.csv's rows) into results.json as \"tracklets\"");
      sub.callback([o, paper_names] {
        for (const std::string& pair : *paper_names) {
          const auto eq = pair.find('=');
          if (eq == std::string::npos || eq == 0 || eq + 1 == pair.size())
            throw sot::InputError("", "--paper-name",
                                  "expected TRACKER=PAPER_ROW or TRACKER/VARIANT=PAPER_ROW, got " + sot::quote_for_error(pair));
          o->report.paper_names[pair.substr(0, eq)] = pair.substr(eq + 1);
        }
        sot::app::eval_command(*o);
      });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_eval() { return kEval; }
