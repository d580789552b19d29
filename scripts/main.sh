#!/usr/bin/env bash
# The main job, end to end on a fresh machine: builds hexapod in release mode and runs the
# flat-walk scenario in the simulator (metrics table, MCAP log and plot in out/flat_walk/).
# Any other scenario: scripts/main.sh obstacle_course (see scenarios/).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null 2>&1 || export PATH="$HOME/.cargo/bin:$PATH"
exec cargo run --release --locked -- sim "${1:-flat_walk}"
