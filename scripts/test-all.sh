#!/usr/bin/env bash
# Every check CI runs, in the order it runs them; any failure stops with a non-zero exit.
#   1. formatting and lints (cargo fmt --check, clippy with warnings as errors, the source
#      layout: scripts/check_layout.py)
#   2. the Rust tests of the whole workspace: unit, integration (one binary, tests/suite), every
#      benchmark once in a shortened form (GMSM_BENCH_QUICK), then the doc tests
#   3. the Python module built from the same build (maturin develop, dev profile, into the
#      virtualenv .venv with its plotting and Dask extras), and the pytest suite (tests/python)
#      against it and the gmsm binary of step 2
#
# One build: every cargo command here selects the whole workspace with its tests, so that the
# features resolve alike and the numeric stack (faer, nalgebra, gmsm-core, gmsm-mechanism) is
# compiled once, and the wheel's build reuses it (only pyo3 and the bindings are compiled for
# it; the script fails if gmsm-mechanism is compiled again). The release wheel, an abi3 wheel
# for any CPython >= 3.9, is built by scripts/build-wheel.sh, not here.
#
# Each phase prints its wall time (`phase ... s`), for the suite's budget (15 minutes on 2 cores
# from a fresh clone; docs/benchmarks.md has the measurements).
set -euo pipefail
cd "$(dirname "$0")/.."

phase_start=$SECONDS
phase() {
    if [ -n "${phase_name:-}" ]; then
        echo "phase $phase_name: $((SECONDS - phase_start)) s"
    fi
    phase_name=$1
    phase_start=$SECONDS
    [ "$1" = end ] || echo "== $1"
}

phase "cargo fmt --check"
cargo fmt --all --check
phase "cargo clippy"
lint() { cargo clippy --workspace --all-targets --quiet -- -D warnings; }
# On fresh clones that had just built the main job, clippy-driver's probe of the compiler
# (`rustc - --print=cfg ...`, which cargo caches in target/.rustc_info.json, a failure too:
# rust-clippy#12623) has failed for a few minutes, reading another compiler's diagnostic text as
# its input, even when run by hand with its input from /dev/null; then it passes. That failure
# is the toolchain's, not the code's: the cache goes and clippy runs again, up to six times half
# a minute apart. Any other failure stops here.
for attempt in 1 2 3 4 5 6 7; do
    if lint_output=$(lint 2>&1); then
        [ -z "$lint_output" ] || printf '%s\n' "$lint_output"
        break
    fi
    if [ "$attempt" = 7 ] || ! grep -q "to learn about target-specific information" <<<"$lint_output"; then
        printf '%s\n' "$lint_output"
        exit 1
    fi
    echo "clippy's probe of the compiler failed (attempt $attempt): target/.rustc_info.json removed, linting again in 30 s"
    rm -f target/.rustc_info.json
    sleep 30
done
phase "source layout"
python3 scripts/check_layout.py

phase "cargo test"
# cargo-nextest, where installed, schedules the tests of all binaries on both cores together
# (cargo test runs one binary at a time, and a binary's one long test leaves a core idle). It
# runs no doc tests. Examples are not linked here: clippy has checked them.
targets=(--workspace --tests --benches)
if cargo nextest --version >/dev/null 2>&1; then
    GMSM_BENCH_QUICK=1 cargo nextest run "${targets[@]}" --cargo-quiet --status-level fail --final-status-level slow
else
    GMSM_BENCH_QUICK=1 cargo test "${targets[@]}" --quiet
fi
cargo test --workspace --doc --quiet

phase "python module into .venv"
python3 -m venv .venv
# shellcheck disable=SC1091
. .venv/bin/activate
python -m pip install --quiet "maturin>=1.9.4,<2" pytest
# The extras' packages (matplotlib, Dask) come from python/pyproject.toml.
log=$(mktemp)
if ! maturin develop --manifest-path python/Cargo.toml --extras plot,dask >"$log" 2>&1; then
    cat "$log" >&2
    exit 1
fi
grep -v "^ *Compiling" "$log" || true
if grep -q "Compiling gmsm-mechanism" "$log"; then
    echo "error: the Python module's build compiled gmsm-mechanism again: its features differ from the test build's (cargo tree -e features)" >&2
    exit 1
fi
rm -f "$log"

phase "pytest"
GMSM_BIN="$PWD/target/debug/gmsm" MPLBACKEND=Agg python -m pytest -q tests/python
phase end
