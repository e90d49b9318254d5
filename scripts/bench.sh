#!/usr/bin/env bash
# Measures the engine's cost the same way every time:
#   1. instruction counts (callgrind) of `fogmwd simulate --method m3`: the whole run, the
#      trajectory generation (EpochCursor::next_epoch) and the engine (Engine::step), inclusive;
#   2. the criterion timings of `cargo bench --bench engine` (skip with --no-criterion);
#   3. wall time and peak resident memory (/usr/bin/time -v) of the 24 h cases: M3, and M4 with
#      the smoother (skip with --no-24h).
# Prints one table; the commit it measured is stamped on top.
#
#   scripts/bench.sh [--no-criterion] [--no-24h] [--no-build]
set -euo pipefail
cd "$(dirname "$0")/.."

criterion=1
long=1
build=1
for a in "$@"; do
    case "$a" in
        --no-criterion) criterion=0 ;;
        --no-24h) long=0 ;;
        --no-build) build=0 ;;
        *) echo "unknown option $a" >&2; exit 2 ;;
    esac
done

bin=./target/release/fogmwd
if [ "$build" = 1 ]; then
    cargo build --release --bin fogmwd >&2
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "commit $(git rev-parse --short HEAD)$(git diff --quiet || echo ' (with local changes)'), $(date -u +%Y-%m-%dT%H:%MZ)"
echo

# 1. Instruction counts.
if command -v valgrind > /dev/null; then
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" \
        "$bin" simulate --method m3 > /dev/null 2> "$tmp/cg.log" || true
    callgrind_annotate --inclusive=yes "$tmp/cg.out" > "$tmp/cg.txt" 2> /dev/null || true
    total=$(grep -E '^==[0-9]+== Collected : ' "$tmp/cg.log" | awk '{print $4}')
    if [ -z "$total" ]; then
        echo "callgrind did not finish (see below); if it stopped at an instruction it does not" >&2
        echo "decode, FOGMWD_PORTABLE_KERNELS=1 counts the portable builds (src/cpu.rs)" >&2
        tail -5 "$tmp/cg.log" >&2
    fi
    # The largest inclusive count of a function whose name matches (an extended regex); none
    # found prints nothing.
    inclusive() {
        { grep -E ":$1 \[" "$tmp/cg.txt" || true; } | awk '{gsub(",", "", $1); print $1}' | sort -n | tail -1
    }
    trajectory=$(inclusive 'fogmwd::scenario::(cursor::)?EpochCursor::next_epoch')
    # The simulation steps the engine through `Engine::advance` (`step` without the solution's
    # survey angles); the FMU through `Engine::step`.
    engine=$(inclusive 'fogmwd::engine::Engine::(step|advance)')
    printf '%-44s %12s\n' "instructions, simulate --method m3" "count"
    printf '%-44s %12.3e\n' "  whole run" "$total"
    printf '%-44s %12.3e\n' "  trajectory (EpochCursor::next_epoch)" "${trajectory:-0}"
    printf '%-44s %12.3e\n' "  engine (Engine::step / advance)" "${engine:-0}"
    echo
else
    echo "valgrind not found: no instruction counts"
    echo
fi

# 2. Criterion.
if [ "$criterion" = 1 ]; then
    cargo bench --bench engine -- --noplot 2> /dev/null \
        | awk '/^[A-Za-z_\/0-9]+ *$/ {name=$1}
               /time:/ {if ($0 !~ /^ /) name=$1; t=$0; sub(/^.*time: */, "", t); printf "%-52s %s\n", name, t}' \
        | sed 's/^/criterion  /'
    echo
fi

# 3. The 24 h cases.
if [ "$long" = 1 ]; then
    day="--duration-s 86400 --build-rate-deg-per-30m 0.5"
    printf '%-44s %10s %12s\n' "24 h run" "wall s" "peak RSS MB"
    for case in "m3" "m4 --smooth"; do
        # shellcheck disable=SC2086
        /usr/bin/time -v "$bin" simulate --method $case $day > /dev/null 2> "$tmp/time.txt"
        wall=$(grep 'Elapsed (wall clock)' "$tmp/time.txt" | awk '{print $NF}')
        rss=$(grep 'Maximum resident set size' "$tmp/time.txt" | awk '{print $NF}')
        printf '%-44s %10s %12.0f\n' "  simulate --method $case" "$wall" "$((rss / 1024))"
    done
fi
