"""A simulation's checkpoint: bytes (and pickles) from which a run goes on as if it had never
stopped, its rows bit for bit those of the run that did not stop."""

import pickle

import numpy as np
import pytest

import gmsm
from conftest import interrupted


def scene():
    return gmsm.Scene.builtin("slider_crank")


def test_a_resumed_run_gives_the_uninterrupted_rows_exactly():
    whole = gmsm.Simulation(scene()).run(t_end=0.6, progress=False)
    first = gmsm.Simulation(scene())
    first.run(t_end=0.3, progress=False)
    for again in (gmsm.Simulation.resume(scene(), first.checkpoint()), pickle.loads(pickle.dumps(first))):
        rest = again.run(t_end=0.6, progress=False)
        assert rest.columns == whole.columns
        for c in whole.columns:
            assert np.array_equal(rest[c], whole[c]), c
        assert rest.stats["steps"] == whole.stats["steps"]


def test_a_checkpoint_of_other_settings_or_no_checkpoint_is_refused():
    sim = gmsm.Simulation(scene())
    sim.run(t_end=0.05, progress=False)
    other = scene().with_values({"analysis.dt": 0.0025})
    with pytest.raises(ValueError, match="another scene or other settings"):
        gmsm.Simulation.resume(other, sim.checkpoint())
    with pytest.raises(ValueError, match="not a gmsm checkpoint"):
        gmsm.Simulation.resume(scene(), b"t,x\n0,1\n")
    # A scene changed in code is its TOML too: its simulation pickles.
    assert pickle.loads(pickle.dumps(gmsm.Simulation(scene().with_params(t_end=0.1)))) is not None


INTERRUPTED = r"""
import sys
import numpy as np
import gmsm
scene = gmsm.Scene.builtin("four_bar").with_values({"analysis.t_end": 10.0})
sim = gmsm.Simulation(scene)
print("running", flush=True)
try:
    sim.run(progress=False, estimate_error=False)
    sys.exit("the run was not interrupted")
except KeyboardInterrupt as e:
    rows = len(e.partial.t)
rest = gmsm.Simulation.resume(scene, sim.checkpoint()).run(progress=False, estimate_error=False)
whole = gmsm.Simulation(scene).run(progress=False, estimate_error=False)
assert all(np.array_equal(rest[c], whole[c]) for c in whole.columns)
print(f"resumed after {rows} rows to {len(rest.t)}", flush=True)
"""


def test_a_run_interrupted_by_ctrl_c_resumes_from_its_checkpoint():
    out, code, _ = interrupted(INTERRUPTED, after=0.5)
    assert code == 0, out
    assert "resumed after" in out and "to 2001" in out, out
