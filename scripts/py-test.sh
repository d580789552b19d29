#!/usr/bin/env bash
# Builds the `hexapod` Python wheel (crates/hexapod-py, pyo3 + maturin), installs it into the
# venv .venv, and tests the INSTALLED package: the pytest suite (which also runs the examples
# and compares against the `hexapod` CLI), mypy's stubtest of the native module's stubs, and
# mypy --strict over the examples and tests (the stubs in use).
# Usage: scripts/py-test.sh        (from anywhere; needs python3 >= 3.9 and cargo; installs
#                                    the pinned Python tools from PyPI)
# Ends with one summary line: "python: N passed, N failed[, N skipped]".
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
crate=crates/hexapod-py

# Pinned test and build tools (versions published on PyPI for CPython 3.9+ / 3.11); rerun-sdk
# and Ray for the tests of the optional extras `hexapod[rerun]` and `hexapod[ray]`.
PY_DEPS=(pytest==9.2.0 numpy==2.4.6 mypy==2.4.1 matplotlib==3.11.2 maturin==1.16.0 mcap==1.6.0 mcap-protobuf-support==0.6.0
         rerun-sdk==0.41.0 ray==2.60.0)

step() { printf '\n== %s ==\n' "$*"; }
if ! command -v cargo >/dev/null 2>&1; then
  [ -x "$HOME/.cargo/bin/cargo" ] && export PATH="$HOME/.cargo/bin:$PATH"
fi
command -v cargo >/dev/null 2>&1 || { echo "cargo not found: install Rust (https://rustup.rs)"; exit 1; }
unset PYTHONPATH

step "venv .venv with ${PY_DEPS[*]}"
venv=$root/.venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c 'import sys' >/dev/null 2>&1; then
  rm -rf "$venv"
  python3 -m venv "$venv"
fi
py=$venv/bin/python
"$py" -m pip install --quiet --disable-pip-version-check "${PY_DEPS[@]}"

step "build the wheel (maturin, release) and install it"
wheels=$(mktemp -d)
scratch=$(mktemp -d)
trap 'rm -rf "$wheels" "$scratch"' EXIT
"$venv/bin/maturin" build --release --locked --manifest-path "$crate/Cargo.toml" --out "$wheels"
"$py" -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps "$wheels"/hexapod-*.whl
"$py" -m pip check

step "the hexapod CLI (for the agreement tests)"
cargo build --locked --bin hexapod
export HEXAPOD_BIN=$root/target/debug/hexapod

step "pytest (against the installed wheel)"
log=$scratch/pytest.log
set +e
"$venv/bin/pytest" "$crate/tests" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e
summary=$(tail -n 1 "$log")
count() { grep -Eo "[0-9]+ $1" <<<"$summary" | awk '{print $1}' || true; }
passed=$(count passed); failed=$(count failed); errors=$(count error); skipped=$(count skipped)
failed=$(( ${failed:-0} + ${errors:-0} ))
if [ "$status" -ne 0 ] || [ "${passed:-0}" -eq 0 ]; then
  echo "FAILED: pytest exited $status"
  echo "python: ${passed:-0} passed, $failed failed"
  exit 1
fi

step "stubtest (hexapod and its native module hexapod._hexapod against their stubs)"
(cd "$scratch" && "$py" -m mypy.stubtest hexapod)

step "mypy --strict over the examples and tests"
"$py" -m mypy --strict --cache-dir "$scratch/mypy-cache" "$crate/examples" "$crate/tests"

step "python tests passed"
echo "python: ${passed} passed, ${failed} failed${skipped:+, $skipped skipped}"
