"""Impacts (docs/guides/bodies-and-drives.md): a flexible pendulum striking a wall.

The shipped scene `pendulum_wall` is an aluminium strip 0.5 m x 20 x 2 mm, pinned, released
horizontal under gravity; its tip strikes a wall 0.25 m beside the pivot with restitution 0.5.
Each impact is located inside its time step: the run lists it with the tip's speed before and
after (`stats["contact_events"]`), and the energy it takes is the `energy.impacts` column, which
the balance counts. Newton's law acts on the strip's rigid-body swing, reversing it at half the
speed; its bending rings on. With matplotlib, the tip's distance from the wall and the energies
over time (pendulum_wall.png).

Run: python examples/python/pendulum_wall.py
"""

import numpy as np

import gmsm


def main():
    result = gmsm.Simulation(gmsm.Scene.builtin("pendulum_wall")).run()
    t, x = np.asarray(result["t"]), np.asarray(result["tip.x"])
    events = result.stats["contact_events"]
    impacts = [e for e in events if e["kind"] == "impact"]
    print("  t s        speed in m/s  out m/s   ratio   lost J")
    for e in impacts:
        ratio = -e["rate_after"] / e["rate_before"]
        print(f"  {e['t']:.6f}  {-e['rate_before']:9.4f}  {e['rate_after']:8.4f}  {ratio:6.3f}  {e['loss']:.4e}")
    # The tip stays on the free side of the wall, and the balance holds with the losses counted.
    assert np.all(x <= 0.25 + 1e-4)
    total, lost = np.asarray(result["energy.total"]), np.asarray(result["energy.impacts"])
    drift = np.max(np.abs(total + lost - total[0]))
    print(f"{len(impacts)} impacts took {lost[-1]:.4f} J; the balance with them drifts {drift:.1e} J")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    top.plot(t, 1e3 * (0.25 - x))
    for e in impacts:
        top.axvline(e["t"], color="0.7", linestyle="--")
    top.set_ylabel("tip from the wall [mm]")
    for name in ["kinetic", "strain", "impacts"]:
        bottom.plot(t, result[f"energy.{name}"], label=name)
    bottom.set_xlabel("t [s]")
    bottom.set_ylabel("energy [J]")
    bottom.legend()
    fig.savefig("pendulum_wall.png", dpi=120)


if __name__ == "__main__":
    main()
