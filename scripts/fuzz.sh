#!/usr/bin/env bash
# Coverage-guided fuzzing with cargo-fuzz/libFuzzer (nightly Rust) of the decoders and file
# formats; the target bodies are `hexapod::fuzz` (src/fuzz/).
#
# Usage: scripts/fuzz.sh [TARGET] [--runs N | --seconds S] [--minimize]
#   TARGET      one of: protocol1 scenario_toml urdf heightmap_csv heightmap_png
#               dynamics_state (default: each in turn)
#   --runs N    inputs per target (default 100000)
#   --seconds S time per target instead
#   --minimize  afterwards, minimise the working corpus into fuzz/corpus/TARGET (cmin)
#
# One libFuzzer process at a time (-jobs=1 -workers=1). Crashes land in
# fuzz/artifacts/TARGET/; a crash that is fixed gets its input committed to
# fuzz/regressions/TARGET/, which `cargo test --test fuzz_corpus` replays on stable Rust.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

all=(protocol1 scenario_toml urdf heightmap_csv heightmap_png dynamics_state)
targets=() limit=(-runs=100000) minimize=0
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) limit=(-runs="$2"); shift 2 ;;
    --seconds) limit=(-max_total_time="$2"); shift 2 ;;
    --minimize) minimize=1; shift ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    -*) echo "unknown option $1" >&2; exit 2 ;;
    *) [[ " ${all[*]} " == *" $1 "* ]] || { echo "unknown target $1 (${all[*]})" >&2; exit 2; }
       targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")

[ -x "$HOME/.cargo/bin/cargo" ] && export PATH="$HOME/.cargo/bin:$PATH"
rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked --version 0.13.2

# No sanitizer: the code under test is safe Rust, where a panic (checked by the target's
# assertions, overflow checks included via -a) is the failure; this runs about 3x faster.
flags=(-O -a --sanitizer "${SANITIZER:-none}")
cargo +nightly fuzz build "${flags[@]}"

# Longest input per target (bytes): a few packets, the shipped URDF (20 kB), a small file.
max_len() {
  case "$1" in
    protocol1) echo 600 ;;
    urdf) echo 32768 ;;
    *) echo 8192 ;;
  esac
}

for t in "${targets[@]}"; do
  work="fuzz/corpus-work/$t"
  mkdir -p "$work" "fuzz/corpus/$t"
  cp -n "fuzz/corpus/$t"/* "$work"/ 2>/dev/null || true
  echo "== $t: ${limit[*]}"
  start=$(date +%s)
  log=$(mktemp)
  (cd "$root" && cargo +nightly fuzz run "${flags[@]}" "$t" "$work" -- \
     "${limit[@]}" -jobs=1 -workers=1 -max_len="$(max_len "$t")" -rss_limit_mb=2048 -print_final_stats=1) \
     >"$log" 2>&1 || { tail -n 60 "$log"; [ -f fuzz-0.log ] && tail -n 60 fuzz-0.log; exit 1; }
  out="$log"; [ -f fuzz-0.log ] && out=fuzz-0.log
  runs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$out" | grep -Eo '[0-9]+$' | tail -1)
  echo "$t: ${runs:-?} inputs in $(( $(date +%s) - start )) s, no crash"
  rm -f "$log" fuzz-0.log
  if [ "$minimize" = 1 ]; then
    # Greedy merge; if that keeps too many files, a set cover of edges only (no counters).
    merge() {
      rm -rf "$2" && mkdir -p "$2"
      cargo +nightly fuzz run "${flags[@]}" "$t" "$2" "$1" -- -max_len="$(max_len "$t")" \
        "${@:3}" >/dev/null 2>&1
    }
    merge "$work" "fuzz/corpus-work/$t.min" -merge=1
    if [ "$(ls "fuzz/corpus-work/$t.min" | wc -l)" -gt 250 ]; then
      merge "fuzz/corpus-work/$t.min" "fuzz/corpus-work/$t.cover" -set_cover_merge=1 -use_counters=0 -use_cmp=0
      rm -rf "fuzz/corpus-work/$t.min" && mv "fuzz/corpus-work/$t.cover" "fuzz/corpus-work/$t.min"
    fi
    rm -rf "fuzz/corpus/$t" && mv "fuzz/corpus-work/$t.min" "fuzz/corpus/$t"
    echo "$t: corpus minimised to $(ls "fuzz/corpus/$t" | wc -l) files," \
      "$(cat "fuzz/corpus/$t"/* | wc -c) bytes"
  fi
done
