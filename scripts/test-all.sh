#!/usr/bin/env bash
# Every check CI runs, in the order it runs them; any failure stops with a non-zero exit.
#   1. formatting and lints (cargo fmt --check, clippy with warnings as errors, the source
#      layout: no import cycle between files but the one kept on purpose)
#   2. the Python wheel built into a fresh virtualenv (.venv) with its plotting and Dask extras
#   3. the Rust tests of the whole workspace (unit, integration, doc tests; with cargo-nextest
#      when it is installed)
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
# cargo-nextest, where installed, schedules the tests of all binaries on both cores together
# (cargo test runs one binary at a time, and a binary's one long test leaves a core idle):
# 385 s against 444 s for the same tests on 2 cores (2026-12-21). It runs no doc tests.
if cargo nextest --version >/dev/null 2>&1; then
    cargo nextest run --workspace --cargo-quiet --status-level fail --final-status-level fail
    cargo test --workspace --doc --quiet
else
    cargo test --workspace --quiet
fi

echo "== benchmarks, once each and shortened"
GMSM_BENCH_QUICK=1 cargo test --benches --quiet

echo "== pytest"
cargo build --quiet --bin gmsm
GMSM_BIN="$PWD/target/debug/gmsm" MPLBACKEND=Agg python -m pytest -q tests/python
