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


def interrupted(script: str, after: float):
    """Runs `script` in a child Python that takes Ctrl-C as an interactive one does (a test
    runner may ignore SIGINT), sends it SIGINT `after` seconds past its first line ("running"),
    and returns its output after that line, its exit code and the seconds from the signal to its
    next line of output."""
    import signal
    import subprocess
    import sys
    import time

    child = subprocess.Popen(
        [sys.executable, "-c", script],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    assert child.stdout.readline().strip() == "running"
    time.sleep(after)
    sent = time.time()
    child.send_signal(signal.SIGINT)
    first = child.stdout.readline()
    answered = time.time() - sent
    rest, _ = child.communicate(timeout=120)
    return first + rest, child.returncode, answered
