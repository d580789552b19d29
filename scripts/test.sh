#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: formatting, lints, the docs, the Rust
# test suite, the no_std proofs and the Python wheel's tests.
# Usage: scripts/test.sh [--under-load] [--times N]     (from anywhere; installs what it needs)
#   --under-load   run beside one busy-loop process per core (as on a busy CI machine)
#   --times N      run the whole suite N times in a row; stop at the first failure
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

under_load=0 times=1
while [ $# -gt 0 ]; do
  case "$1" in
    --under-load) under_load=1 ;;
    --times) times=${2:?--times needs a count}; shift ;;
    *) echo "scripts/test.sh: unknown option $1 (use --under-load, --times N)"; exit 2 ;;
  esac
  shift
done
if [ "$under_load" = 1 ] || [ "$times" != 1 ]; then
  loads=()
  if [ "$under_load" = 1 ]; then
    for _ in $(seq "$(nproc)"); do (while :; do :; done) & loads+=($!); done
    echo "== under load: busy loops ${loads[*]} on $(nproc) cores =="
  fi
  trap '[ ${#loads[@]} -gt 0 ] && kill "${loads[@]}" 2>/dev/null' EXIT
  for run in $(seq "$times"); do
    echo "== suite run $run of $times =="
    "$0" || { echo "FAILED: suite run $run of $times"; exit 1; }
  done
  echo "== $times suite run(s) passed${loads:+ under load} =="
  exit 0
fi

step() { printf '\n== %s ==\n' "$*"; }
need_cargo() {
  if ! command -v cargo >/dev/null 2>&1; then
    [ -x "$HOME/.cargo/bin/cargo" ] && export PATH="$HOME/.cargo/bin:$PATH"
  fi
  command -v cargo >/dev/null 2>&1 || { echo "cargo not found: install Rust (https://rustup.rs)"; exit 1; }
}
need_cargo
rustup component add rustfmt clippy >/dev/null 2>&1 || true

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy (all targets, warnings are errors)"
cargo clippy --workspace --all-targets --locked -- -D warnings

step "cargo doc (every crate, warnings are errors: broken and private links)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked --quiet

step "cargo test"
results=$(mktemp)
cargo test --locked 2>&1 | tee "$results"
passed=$(grep -Eo 'test result: [a-zA-Z]+\. [0-9]+ passed' "$results" | awk '{s+=$4} END {print s+0}')
rm -f "$results"

step "no_std: hexapod-core without std"
nostd_target=target/nostd-check
if rustup target add thumbv7em-none-eabihf >/dev/null 2>&1; then
  cargo build -p hexapod-core --no-default-features --features libm --target thumbv7em-none-eabihf --locked
  (cd crates/hexapod-nostd-check && CARGO_TARGET_DIR="$root/$nostd_target" \
     cargo build --locked --target thumbv7em-none-eabihf)
else
  echo "(rustup cannot add thumbv7em-none-eabihf here: embedded build skipped)"
fi
(cd crates/hexapod-nostd-check && CARGO_TARGET_DIR="$root/$nostd_target" cargo build --locked)

step "no_std negative control: the check must fail once std is linked"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cp -r crates/hexapod-nostd-check "$scratch/check"
sed -i "s#path = \"../hexapod-core\"#path = \"$root/crates/hexapod-core\"#; s#features = \[\"libm\"\]#features = [\"libm\", \"std\"]#" "$scratch/check/Cargo.toml"
if (cd "$scratch/check" && CARGO_TARGET_DIR="$root/$nostd_target-std" cargo build 2>"$scratch/log"); then
  echo "FAILED: the no_std check built with std linked; it proves nothing"; exit 1
fi
grep -q "duplicate lang item" "$scratch/log" || { cat "$scratch/log"; echo "FAILED: unexpected error"; exit 1; }
echo "ok: with std linked the check fails with: $(grep -m1 'duplicate lang item' "$scratch/log")"

step "Python wheel: build, install in .venv, pytest against the installed wheel, stubtest"
py_log=$(mktemp)
scripts/py-test.sh 2>&1 | tee "$py_log"
py_passed=$(tail -n 1 "$py_log" | awk '/^python:/{print $2}')
rm -f "$py_log"
passed=$((passed + ${py_passed:-0}))

step "all tests passed"
echo "tests: $passed passed, 0 failed"
