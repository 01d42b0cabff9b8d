"""Shared fixtures: matplotlib without a display, the CLI binary, a temporary directory."""

import os
import pathlib

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def gmsm_bin() -> str:
    """The `gmsm` binary the test command built (GMSM_BIN, else target/debug/gmsm)."""
    path = os.environ.get("GMSM_BIN", str(ROOT / "target" / "debug" / "gmsm"))
    assert os.path.exists(path), f"build the CLI first (cargo build --bin gmsm): {path} missing"
    return path
