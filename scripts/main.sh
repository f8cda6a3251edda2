#!/usr/bin/env bash
# The main job is scripts/reproduce.sh (build, generate the default dataset, train the learned
# trackers whose weights are missing, run every experiment of configs/experiments/paper/ and print
# the tables beside the paper's). This name is kept for older instructions; it passes every flag on.
set -euo pipefail
exec bash "$(dirname "$0")/reproduce.sh" "$@"
