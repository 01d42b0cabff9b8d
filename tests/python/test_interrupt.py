"""Ctrl-C in a run: it stops within a second, after a whole step, as a KeyboardInterrupt that
carries every row computed (`.partial`), and the next run is not interrupted."""

from conftest import interrupted

SCRIPT = r"""
import sys, time
import gmsm
sim = gmsm.Simulation(gmsm.Scene.builtin("four_bar").with_params(t_end=600.0))
print("running", flush=True)
try:
    sim.run(progress=False, estimate_error=False)
except KeyboardInterrupt as e:
    rows = len(e.partial.t)
    assert rows == len(e.partial["B.dx"]) and e.kind == "interrupted" and e.t > 0, e
    nxt = gmsm.Simulation(gmsm.Scene.builtin("slider_crank").with_params(t_end=0.05)).run(progress=False)
    print(f"interrupted with {rows} rows; the next run has {len(nxt.t)}", flush=True)
    sys.exit(0)
sys.exit("the run was not interrupted")
"""


def test_ctrl_c_stops_a_run_within_a_second_and_keeps_its_rows():
    out, code, answered = interrupted(SCRIPT, after=1.0)
    assert code == 0 and answered < 2.0, out
    assert "interrupted with" in out and "the next run has 11" in out, out
    assert int(out.split("interrupted with ")[1].split()[0]) > 10, out

SWEEP = r"""
import sys
import gmsm
scene = gmsm.Scene.builtin("slider_crank")
cases = [{"materials.aluminium.E": 50e9 + 1e9 * k} for k in range(60)]
print("running", flush=True)
try:
    gmsm.sweep(scene, cases=cases)
except KeyboardInterrupt as e:
    p = e.partial
    assert 0 < len(p) < 60 and set(p["status"]) == {"ok"}, p
    for n, row in p.iterrows():
        assert row["materials.aluminium.E"] == cases[n]["materials.aluminium.E"]
    one = gmsm.sweep(scene, cases=[cases[p.index[0]]])
    assert one["slider.x.final"][0] == p["slider.x.final"].iloc[0]
    print(f"interrupted with {len(p)} cases", flush=True)
    sys.exit(0)
sys.exit("the sweep was not interrupted")
"""


def test_ctrl_c_stops_a_sweep_within_a_second_and_keeps_the_finished_cases():
    out, code, answered = interrupted(SWEEP, after=2.0)
    assert code == 0 and answered < 2.0, out
    assert "interrupted with" in out, out
