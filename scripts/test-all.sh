#!/usr/bin/env bash
# Every check CI runs, in the order it runs them; any failure stops with a non-zero exit.
#   1. formatting and lints (cargo fmt --check, clippy with warnings as errors)
#   2. the Rust tests of the whole workspace (unit, integration, doc tests)
#   3. once the Python package exists: the wheel built into a fresh virtualenv, then pytest
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --quiet -- -D warnings
echo "== cargo test"
cargo test --workspace --quiet

if [ -f python/pyproject.toml ]; then
  echo "== python wheel + pytest"
  python3 -m venv .venv
  # shellcheck disable=SC1091
  . .venv/bin/activate
  python -m pip install --quiet --upgrade pip
  python -m pip install --quiet ./python pytest
  python -m pytest -q tests/python
else
  echo "== python: no python/pyproject.toml yet, nothing to test"
fi
