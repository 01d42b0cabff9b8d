#!/usr/bin/env bash
# Builds the docs (docs/, an mdBook) into target/book; `--open` opens them. Installs mdBook
# from crates.io when it is missing. Not part of the test command: the docs' contents are
# tested there (every TOML block, `gmsm` command and Python snippet runs), their rendering here.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v mdbook >/dev/null 2>&1; then
    cargo install mdbook --locked --version "^0.5"
fi
mdbook build docs "$@"
echo "docs: target/book/index.html"
