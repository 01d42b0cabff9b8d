#!/usr/bin/env bash
# Every check CI runs, in the order it runs them; any failure stops with a non-zero exit.
#   1. formatting and lints (cargo fmt --check, clippy with warnings as errors, the source
#      layout: no import cycle between files but the one kept on purpose)
#   2. the Python wheel built into a fresh virtualenv (.venv) with its plotting and Dask extras
#   3. the Rust tests of the whole workspace (unit, integration, doc tests)
#   4. every benchmark run once, shortened (GMSM_BENCH_QUICK): they still build and run
#   5. the pytest suite (tests/python) against the installed wheel and the gmsm binary
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --quiet -- -D warnings
echo "== source layout"
python3 scripts/check_layout.py

echo "== python wheel into .venv"
python3 -m venv .venv
# shellcheck disable=SC1091
. .venv/bin/activate
python -m pip install --quiet --upgrade pip
python -m pip install --quiet "./python[plot,dask]" pytest

echo "== cargo test"
cargo test --workspace --quiet

echo "== benchmarks, once each and shortened"
GMSM_BENCH_QUICK=1 cargo test --benches --quiet

echo "== pytest"
cargo build --quiet --bin gmsm
GMSM_BIN="$PWD/target/debug/gmsm" MPLBACKEND=Agg python -m pytest -q tests/python
