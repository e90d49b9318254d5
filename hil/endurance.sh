#!/usr/bin/env bash
# The endurance benchmark (docs/reliability.md): the HIL bench paced to real time for an hour or
# more, one frame per 10 ms into FogMwd.fmu, with the bench's resident memory sampled every
# minute. Not part of CI. Writes OUT/report.json (the bench's, with the latency figures),
# OUT/rss.csv (elapsed s, RSS kB) and OUT/summary.txt.
#
#   hil/endurance.sh [SECONDS] [OUT]     default 3720 s (62 min of frames), target/endurance
#
# After `cargo build --release` and `./target/release/fogmwd fmu`; PYTHON defaults to the
# project's environment, .venv/bin/python (tests/run_all.sh creates it). The binary and the FMU
# are copied into OUT first, so rebuilding during the run changes nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_OF_FRAMES=${1:-3720}
OUT=${2:-target/endurance}
PYTHON=${PYTHON:-.venv/bin/python}
mkdir -p "$OUT"
cp target/release/fogmwd "$OUT/fogmwd"
cp target/fmu/FogMwd.fmu "$OUT/FogMwd.fmu"

"$PYTHON" hil/bench.py --fogmwd "$OUT/fogmwd" --fmu "$OUT/FogMwd.fmu" \
    --positions "30,60,45" --dwell-s "$SECONDS_OF_FRAMES" --realtime \
    --max-deadline-misses 1000000000 --json "$OUT/report.json" >"$OUT/bench.log" 2>&1 &
BENCH=$!
echo "elapsed_s,rss_kb" >"$OUT/rss.csv"
START=$(date +%s)
# The first sample a minute in: the frames are generated and the FMU loaded by then.
while sleep 60 && kill -0 "$BENCH" 2>/dev/null; do
  RSS=$(awk '/^VmRSS/ {print $2}' "/proc/$BENCH/status" 2>/dev/null || true)
  if [ -n "$RSS" ]; then echo "$(( $(date +%s) - START )),$RSS" >>"$OUT/rss.csv"; fi
done
set +e
wait "$BENCH"
STATUS=$?
set -e
{
  echo "bench exit status: $STATUS"
  echo "RSS first (a minute in) and last sample (elapsed s, kB): $(sed -n 2p "$OUT/rss.csv") / $(tail -1 "$OUT/rss.csv")"
  "$PYTHON" - "$OUT/report.json" <<'PY'
import json, sys
lat = json.load(open(sys.argv[1]))["latency"]
print("steps {n}, deadline misses {deadline_misses} (budget {budget_ms} ms)".format(n=lat.get("steps", "?"), **lat))
print("latency p99.9 {p99_9_ms:.3f} ms, max {max_ms:.3f} ms; FMU step p99.9 {compute_p99_9_ms:.3f} ms, max {compute_max_ms:.3f} ms".format(**lat))
PY
} >"$OUT/summary.txt" 2>&1
cat "$OUT/summary.txt"
