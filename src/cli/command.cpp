#include "src/cli/command.hpp"

#include <stdexcept>

namespace sot::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> all = [] {
    std::vector<Command> list{cmd_cache(),   cmd_config(),       cmd_cue_quality(), cmd_cues(),         cmd_eval(),
                              cmd_generate(), cmd_info(),        cmd_merge(),       cmd_plan(),         cmd_render_cues(),
                              cmd_render_tracklets(), cmd_run(), cmd_slurm(), cmd_stats(),       cmd_trackers(),     cmd_tracklets(),
                              cmd_train()};
    for (std::size_t i = 0; i < list.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (list[i].name == list[j].name) throw std::logic_error("duplicate sotbench command '" + list[i].name + "'");
    return list;
  }();
  return all;
}

}  // namespace sot::cli
