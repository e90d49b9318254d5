#!/usr/bin/env bash
# Every test of the project: formatting, lints, Rust tests, and the Python tests against the
# release binary, in a virtual environment created here from tests/requirements.txt.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --release -- -D warnings
echo "== cargo test"
cargo test --workspace --release
echo "== cargo build (release binary for the Python tests)"
cargo build --workspace --release
echo "== memcheck (valgrind on the FMU library; skipped without valgrind)"
bash tests/memcheck.sh

VENV=.venv
REQ=tests/requirements.txt
if [ ! -x "$VENV/bin/python" ] || ! cmp -s "$REQ" "$VENV/requirements.installed"; then
  echo "== creating the Python environment in $VENV"
  rm -rf "$VENV"
  python3 -m venv "$VENV"
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r "$REQ"
  cp "$REQ" "$VENV/requirements.installed"
fi
echo "== pytest"
./target/release/fogmwd fmu  # packs target/fmu/FogMwd.fmu for tests/python/test_fmu.py
./target/release/fogmwd fmu --model DrillModel  # target/fmu/DrillModel.fmu for test_coupled.py
FOGMWD_BIN="$PWD/target/release/fogmwd" "$VENV/bin/python" -m pytest tests/python -q -n 2 --dist loadfile --durations 15
