#!/usr/bin/env bash
# The main job, end to end on a fresh machine: builds hexapod in release mode and runs the
# kinematics demo (the simulated scenario takes its place when the simulator lands).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null 2>&1 || export PATH="$HOME/.cargo/bin:$PATH"
cargo build --release --locked
echo "Neutral stance of the PhantomX Mark II (feet in m, body frame; joints in rad):"
target/release/hexapod kinematics stance
echo "Inverse kinematics of one foot target, and a target out of reach:"
target/release/hexapod kinematics ik --leg lf --foot 0.2,0.16,-0.1
target/release/hexapod kinematics ik --leg lf --foot 0.4,0.3,-0.1 || true
