#!/usr/bin/env bash
# Whole-process timings of the main job, side by side with another build of glparity
# (say, the last release or main), in one hyperfine invocation per command so both run
# under the same machine state. docs/measurements.md quotes its medians.
#
#   bash bench/cli-bench.sh NEW_GLPARITY BASELINE_GLPARITY [OUT_DIR]
#
# Commands (the default scene unless named):
#   run --out DIR          the main job, with its images
#   run --no-images        the check alone
#   --version, backends    start-up (no rendering)
#   corpus                 run tests/scenes/*.json --no-images
# Each: 1 warm-up, then 5 runs (GLP_BENCH_RUNS; the corpus GLP_BENCH_CORPUS_RUNS, default
# the same). GLP_BENCH_ONLY="run-out version" runs only those. Writes OUT_DIR/<name>.md
# and .json (hyperfine's --export-markdown / --export-json). Needs hyperfine (Debian:
# apt-get install hyperfine).
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: bash bench/cli-bench.sh NEW_GLPARITY BASELINE_GLPARITY [OUT_DIR]" >&2
  exit 2
fi
NEW="$(realpath "$1")"
BASE="$(realpath "$2")"
OUT="${3:-bench-out}"
RUNS="${GLP_BENCH_RUNS:-5}"
CORPUS_RUNS="${GLP_BENCH_CORPUS_RUNS:-$RUNS}"
ONLY="${GLP_BENCH_ONLY:-}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
command -v hyperfine >/dev/null || { echo "bench: hyperfine not found (apt-get install hyperfine)" >&2; exit 2; }
mkdir -p "$OUT"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
bench() {
  local name="$1" runs="$2"; shift 2
  local args="$*"
  if [ -n "$ONLY" ] && [[ " $ONLY " != *" $name "* ]]; then return; fi
  hyperfine --warmup 1 --runs "$runs" -N --ignore-failure \
    --prepare "rm -rf $TMP/new $TMP/base" \
    --export-markdown "$OUT/$name.md" --export-json "$OUT/$name.json" \
    -n "new: $name" "$NEW ${args//@DIR@/$TMP/new}" \
    -n "baseline: $name" "$BASE ${args//@DIR@/$TMP/base}"
}
bench run-out "$RUNS" "run --out @DIR@ -q"
bench run-no-images "$RUNS" "run --no-images -q"
bench version "$RUNS" "--version"
bench backends "$RUNS" "backends"
CORPUS="$(ls "$ROOT"/tests/scenes/*.json | tr '\n' ' ')"
bench corpus "$CORPUS_RUNS" "run $CORPUS --no-images -q"
echo "bench: results in $OUT/*.md"
