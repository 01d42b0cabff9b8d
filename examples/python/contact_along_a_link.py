"""Contact along a link (docs/guides/bodies-and-drives.md): a strip lifted off a floor, and a
strip wrapped onto a drum.

The shipped strip_lift_off: a steel strip 1.5 m x 20 x 1 mm lies on a rigid floor, and a clamp
lifts one end by h. The part near the free end stays flat on the floor and the rest is a beam
leaving it tangentially, without a moment, where its weight q per length lets it:
(72 EI h / q)^(1/4) from the lift at small deflection (with a pin instead of the clamp, 24 in
place of 72). The lift carries the weight of part of the free length; the floor the rest, some
of it as a line force at the lift-off point.

The shipped strip_on_drum: the same strip, 0.3 m long, is clamped on top of a drum of radius
R = 0.1 m and pushed down at its tip by up to P = 40 N. It wraps onto the drum from the clamp
and leaves it where the free part's moment has come down to EI/R: about EI/(P R) from the tip
at small deflection (on this small drum the free part bends far more, and is longer). Along the
load path it starts to wrap where the free cantilever's clamp moment reaches EI/R.

With matplotlib, the lifted strips (contact_along_a_link.png).

Run: python examples/python/contact_along_a_link.py
"""

import gmsm

E, B, T, RHO, G = 210e9, 0.02, 0.001, 7850.0, 9.81
EI, Q = E * B * T**3 / 12, RHO * B * T * G


def lifted(h, rotation="clamped"):
    """The shipped strip_lift_off, lifted h at its start by a ground joint of `rotation`."""
    values = {"links.strip.start": [0.0, h], "joints.lift.rotation": rotation}
    return gmsm.Scene.builtin("strip_lift_off").with_values(values)


def main():
    print("lifted   h mm   free length m   (k EI h/q)^(1/4)   lift N   floor N")
    shapes = []
    for rotation, k in (("clamped", 72), ("pinned", 24)):
        for h in (0.002, 0.01, 0.05, 0.2):
            res = gmsm.solve_static(lifted(h, rotation))
            c = res.contacts["tip"]
            free = 1.5 - c["lying"]
            theory = (k * EI * h / Q) ** 0.25
            lift = res.reactions["lift"]["Fy"]
            # The floor and the lift carry the strip's weight between them.
            assert abs(lift + c["force"] - Q * 1.5) < 1e-9 * Q
            if h <= 0.002:
                assert abs(free / theory - 1) < 2e-5, (rotation, free, theory)
            print(f"{rotation:8} {1e3 * h:6.1f}   {free:13.6f}   {theory:16.6f}   {lift:6.4f}   {c['force']:7.4f}")
            if rotation == "clamped":
                shapes.append((h, res.shape("strip")))

    radius, push = 0.1, 40.0
    path = gmsm.path(gmsm.Scene.builtin("strip_on_drum").with_values({"path.max_step": 0.05}))
    onset = next(e["index"] for e in path.events if e["kind"] == "contact")
    print(f"\non a drum of radius {radius} m the strip starts to wrap at P = {path['lambda'][onset] * push:.4f} N")
    print("  P N      wrapped m   free length m   EI/(P R) m (small deflection)")
    rows = list(zip(path["lambda"][onset:], path["clamp.lying"][onset:]))
    for lam, wrapped in rows[::8] + rows[-1:]:
        p = lam * push
        print(f"  {p:7.3f}  {wrapped:9.6f}   {0.3 - wrapped:13.6f}   {EI / (p * radius):10.6f}")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(8, 3))
    for h, shape in shapes:
        ax.plot(shape["x"], 1e3 * shape["y"], label=f"lifted {1e3 * h:g} mm")
    ax.axhline(0.0, color="0.3", linewidth=2)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [mm]")
    ax.set_title("a clamped strip lifted off a floor")
    ax.legend()
    fig.tight_layout()
    fig.savefig("contact_along_a_link.png", dpi=120)
    print("wrote contact_along_a_link.png")


if __name__ == "__main__":
    main()
