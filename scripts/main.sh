#!/usr/bin/env bash
# The main job, end to end on a fresh machine: builds hexapod in release mode and runs the
# kinematics demo (the simulated scenario takes its place when the simulator lands).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null 2>&1 || export PATH="$HOME/.cargo/bin:$PATH"
cargo build --release --locked
bin=target/release/hexapod
echo "Neutral stance of the PhantomX Mark II, foot positions (m, body frame) -> joint angles (rad):"
for leg in lf lm lr rf rm rr; do
  foot=$("$bin" kinematics fk --leg "$leg" --joints 0,-0.468079,1.818317 | sed 's/.*"foot":\[\([^]]*\)\].*/\1/')
  "$bin" kinematics ik --leg "$leg" --foot "$foot"
done
