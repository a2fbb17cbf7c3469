#!/usr/bin/env bash
# Runs every Google Benchmark program of a build (BUILD/bin/*_bench, from tests/bench/*_bench.cpp) one after
# another and writes, per program, its console table to OUT/<name>.txt (also shown) and its results as JSON
# to OUT/<name>.json. Extra arguments go to every program (e.g. --benchmark_filter=..., or
# --benchmark_min_time=0.01 for a quick pass).
#
#   bash scripts/run_benchmarks.sh [-b BUILD] [-o OUT] [-- BENCHMARK_ARGS...]
#
# BUILD defaults to build, OUT to out/benchmarks. Numbers measured while other work shares the machine are
# noisy: the JSON's context records the load average.
set -euo pipefail

build=build
out=out/benchmarks
while [[ $# -gt 0 ]]; do
  case "$1" in
    -b) build="$2"; shift 2 ;;
    -o) out="$2"; shift 2 ;;
    --) shift; break ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "run_benchmarks.sh: unknown argument '$1' (use -b BUILD, -o OUT, -- BENCHMARK_ARGS...)" >&2; exit 2 ;;
  esac
done

shopt -s nullglob
programs=("$build"/bin/*_bench)
if [[ ${#programs[@]} -eq 0 ]]; then
  echo "run_benchmarks.sh: no benchmark programs in $build/bin (build them: cmake --build $build)" >&2
  exit 1
fi
mkdir -p "$out"
start=$(date +%s)
for program in "${programs[@]}"; do
  name=$(basename "$program")
  echo "== $name"
  program_start=$(date +%s)
  "$program" --benchmark_out="$out/$name.json" --benchmark_out_format=json "$@" | tee "$out/$name.txt"
  echo "== $name: $(( $(date +%s) - program_start )) s"
done
echo "All benchmarks: $(( $(date +%s) - start )) s; results in $out/"
