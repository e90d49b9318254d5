#!/usr/bin/env bash
# Regenerates docs/results.md and docs/figures/ from the release binary (built here first).
# Arguments go to scripts/results.py (--runs N, --quick, --out FILE, --no-figures).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bin fogmwd
python3 scripts/results.py "$@"
