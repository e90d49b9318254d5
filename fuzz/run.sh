#!/usr/bin/env bash
# Deep fuzz runs (docs/reliability.md): each target for SECONDS or RUNS executions, whichever
# comes first, from a copy of its committed corpus (fuzz/corpus-run/, not committed), with
# libFuzzer's final statistics; a table of executions and results at the end.
#
#   fuzz/run.sh [SECONDS] [RUNS] [TARGET...]     default 600 s, 1000000 runs, every target
#
# Needs cargo-fuzz (`cargo install cargo-fuzz`); RUSTC_BOOTSTRAP=1 lets the stable compiler
# take libFuzzer's flags; -s none: no sanitizer (safe Rust behind the C ABI).
set -uo pipefail
cd "$(dirname "$0")"
SECONDS_EACH=${1:-600}
RUNS=${2:-1000000}
shift 2 2>/dev/null || shift $#
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=(fmu_state_bytes fmu_state_cbor fmu_calls frames recorded psins wellpath)
export RUSTC_BOOTSTRAP=1
cargo fuzz build -s none -O
mkdir -p corpus-run
for t in "${TARGETS[@]}"; do
  rm -rf "corpus-run/$t" && cp -r "corpus/$t" "corpus-run/$t"
  cargo fuzz run -s none -O "$t" "corpus-run/$t" -- -max_total_time="$SECONDS_EACH" \
      -runs="$RUNS" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      >"corpus-run/$t.log" 2>&1
  status=$?
  execs=$(grep -o "stat::number_of_executed_units: *[0-9]*" "corpus-run/$t.log" | grep -o "[0-9]*$")
  secs=$(grep -o "stat::average_exec_per_sec: *[0-9]*" "corpus-run/$t.log" | grep -o "[0-9]*$")
  result=$([ $status -eq 0 ] && echo "no crash, hang or fatal status" || echo "FAILED (see corpus-run/$t.log, artifacts/$t/)")
  printf "%-16s %10s executions  %8s exec/s  %s\n" "$t" "${execs:-?}" "${secs:-?}" "$result"
done
