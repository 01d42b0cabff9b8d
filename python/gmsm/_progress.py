"""A progress bar for runs in a Jupyter notebook, where stderr is not a terminal and the
terminal bar of the Rust side cannot show. ``Simulation.run`` asks for one when it has no
terminal; outside a notebook there is none (and no IPython is needed)."""

import time
from typing import Callable, Optional

#: Like the terminal bar: only a run that has taken this long (s) shows one.
SHOW_AFTER = 1.0


def notebook_bar() -> Optional[Callable[[float, float, bool], None]]:
    """A callable ``update(t, t_end, done)`` that draws the bar in the cell's output, or None
    outside a notebook kernel."""
    try:
        from IPython import get_ipython
    except ImportError:
        return None
    shell = get_ipython()
    if shell is None or type(shell).__name__ != "ZMQInteractiveShell":
        return None
    from IPython.display import HTML, display

    start = time.monotonic()
    handle = None

    def update(t: float, t_end: float, done: bool = False) -> None:
        nonlocal handle
        elapsed = time.monotonic() - start
        if handle is None and elapsed < SHOW_AFTER:
            return
        share = min(1.0, t / t_end) if t_end > 0 else 1.0
        html = HTML(
            f'<progress value="{share:.4f}" max="1" style="width:40ch"></progress> '
            f"t = {t:.4g} of {t_end:.4g} s, {elapsed:.1f} s{' (done)' if done else ''}"
        )
        if handle is None:
            handle = display(html, display_id=True)
        else:
            handle.update(html)

    return update
