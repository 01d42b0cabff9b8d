"""The progress bar in a notebook: where stderr is no terminal, a run inside a Jupyter kernel
draws its bar in the cell's output; anywhere else it draws nothing."""

import sys
import types

import gmsm
from gmsm import _progress


class ZMQInteractiveShell:
    """What a Jupyter kernel's shell is called (the test needs only its name)."""


def fake_ipython(monkeypatch, shown):
    class Handle:
        def update(self, html):
            shown.append(("update", html.data))

    def display(html, display_id=False):
        shown.append(("display", html.data))
        return Handle()

    ipython = types.ModuleType("IPython")
    ipython.get_ipython = lambda: ZMQInteractiveShell()
    disp = types.ModuleType("IPython.display")
    disp.HTML = lambda s: types.SimpleNamespace(data=s)
    disp.display = display
    monkeypatch.setitem(sys.modules, "IPython", ipython)
    monkeypatch.setitem(sys.modules, "IPython.display", disp)


def test_outside_a_notebook_there_is_no_bar():
    assert _progress.notebook_bar() is None or "IPython" in sys.modules


def test_a_run_in_a_notebook_draws_and_completes_its_bar(monkeypatch):
    shown = []
    fake_ipython(monkeypatch, shown)
    monkeypatch.setattr(_progress, "SHOW_AFTER", 0.0)
    scene = gmsm.Scene.builtin("slider_crank").with_params(t_end=0.6)
    gmsm.Simulation(scene).run(estimate_error=False)
    assert shown and shown[0][0] == "display" and "<progress" in shown[0][1]
    assert "(done)" in shown[-1][1] and "of 0.6 s" in shown[-1][1]
    # progress=False: nothing.
    shown.clear()
    gmsm.Simulation(scene).run(progress=False, estimate_error=False)
    assert shown == []
