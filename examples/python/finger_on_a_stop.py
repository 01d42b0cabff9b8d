"""Stops (docs/guides/bodies-and-drives.md): a gripper finger closing onto its stop.

The shipped scene `finger_stop` is a spring-steel leaf 80 x 10 x 0.5 mm on a pivot with a return
spring (0.05 N m/rad) and a stop that lets it close 0.05 rad. A tendon pulls its tip down. A
sweep of the tendon force gives the finger's closing curve: the pivot turns on its spring until
the stop, then holds there and the leaf bends. Until the stop closes its moment is zero; after,
the spring's moment stays at k 0.05 rad = 0.0025 N m and the stop takes the rest of the tendon's
moment about the pivot. With matplotlib, the curve (finger_stop.png) and the finger at the
largest pull, with its stop closed (finger_stop_shape.png).

Run: python examples/python/finger_on_a_stop.py
"""

import numpy as np

import gmsm

K, CLOSING = 0.05, 0.05  # N m/rad, rad


def closing_curve(forces):
    """One static solve per tendon force: the pivot's angle and moments, the tip's drop."""
    base = gmsm.Scene.builtin("finger_stop")
    cases = [{"joints.tip.force.1": -f} for f in forces]
    return gmsm.sweep(base, cases=cases)


def main():
    forces = np.linspace(0.005, 0.3, 24)
    table = closing_curve(forces)
    travel, stop = table["pivot.travel"].to_numpy(), table["pivot.stop"].to_numpy()
    closed = np.isclose(travel, -CLOSING, atol=1e-12)
    # Open: the stop exerts nothing; closed: the pivot's moment is the spring's and the stop's.
    assert np.all(stop[~closed] == 0.0) and np.all(stop[closed] > 0.0)
    spring = -K * travel
    pivot = table["pivot.M"].to_numpy()
    assert np.allclose(pivot[closed], stop[closed] + spring[closed], rtol=1e-9)
    first = forces[np.argmax(closed)]
    print(f"the finger closes onto its stop between {forces[np.argmax(closed) - 1]:.3f} and {first:.3f} N")
    print("  force N   angle rad   stop N m    tip drop mm")
    for f, a, s, y in zip(forces[::4], travel[::4], stop[::4], table["tip.y"].to_numpy()[::4]):
        print(f"  {f:7.3f}  {a:+9.5f}  {s:9.2e}  {-1e3 * y:9.3f}")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        import gmsm.plot
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(forces, -1e3 * table["tip.y"], "o-", label="tip drop [mm]")
    ax.plot(forces, 1e3 * stop, "s-", label="stop moment [N mm]")
    ax.axvline(first, color="0.6", linestyle="--", label="stop closed")
    ax.set_xlabel("tendon force [N]")
    ax.legend()
    fig.savefig("finger_stop.png", dpi=120)
    pulled = gmsm.Scene.builtin("finger_stop").with_values({"joints.tip.force.1": -forces[-1]})
    gmsm.plot.static_shape(gmsm.solve_static(pulled), path="finger_stop_shape.png")


if __name__ == "__main__":
    main()
