#!/usr/bin/env bash
# Leak and memory check of the FMU library (docs/reliability.md): valgrind memcheck on N full
# lifecycle cycles of target/release/libFogMwd.so, loaded with dlopen (fmu/examples/memcheck.rs:
# instantiate, setup, initialize, doStep, get, get/serialize/deserialize/set state, a refused
# state, terminate, reset, re-initialize, free). Fails on any memory error or any byte definitely
# lost. Skipped (exit 0) when valgrind is not installed.
#
#   tests/memcheck.sh [N]      default 20 cycles (about 30 s on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-20}
if ! command -v valgrind >/dev/null; then
  echo "memcheck: valgrind not installed, skipped"
  exit 0
fi
cargo build --release -p fogmwd-fmu --lib --example memcheck
LOG=target/memcheck.log
# The portable kernels: the same source and results as the AVX builds (src/cpu.rs), and every
# encoding of theirs is one valgrind decodes.
FOGMWD_PORTABLE_KERNELS=1 valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite \
    --errors-for-leak-kinds=definite --error-exitcode=1 --log-file="$LOG" \
    target/release/examples/memcheck target/release/libFogMwd.so "$N"
grep -E "definitely lost|ERROR SUMMARY|total heap usage" "$LOG" | sed 's/^==[0-9]*== */memcheck: /'
# No summary line means nothing was lost at all ("All heap blocks were freed").
if grep -q "definitely lost: [1-9]" "$LOG"; then
  echo "memcheck: bytes definitely lost (see $LOG)" >&2
  exit 1
fi
