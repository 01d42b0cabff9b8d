"""Contact along a load path (docs/paths-and-modes.md): a compliant gripper closing on a cylinder.

The shipped scene `gripper_grasp` has two spring-steel leaves 60 x 10 x 0.5 mm standing on jaws
that an actuator drives towards each other, with a rigid pad 10 mm long pointing inwards from
each leaf's top, and a cylinder 20 mm in diameter between the pads. The stroke is a held
displacement of each jaw (20 mm at full value), so the path is displacement control: the jaws
carry the unbent fingers for the first 10 mm, the pads touch the cylinder there (the path's
"contact" points), and from there the leaves bend and the grip force grows. Just after the
touch the grip grows as a cantilever's tip stiffness 3 EI / L^3 (the pad's force passes through
the leaf's tip); the curve then bends as the pads slide up the cylinder and tilt. With
matplotlib, the grip curve (gripper_grasp.png) and the gripper at full stroke
(gripper_grasp_shape.png).

Run: python examples/python/gripper_grasp.py
"""

import numpy as np

import gmsm

EI = 200e9 * 0.010 * 0.0005**3 / 12  # N m^2, a leaf
LEAF = 0.06  # m


def grip_curve():
    """The grip force against the stroke, finely stepped (the stability count is left to the test)."""
    scene = gmsm.Scene.builtin("gripper_grasp").with_values({"path.max_step": 0.1, "path.stability": False})
    return gmsm.path(scene)


def main():
    res = grip_curve()
    stroke, grip = res["stroke.dx"], res["left_tip.contact"]
    touches = [e["index"] for e in res.events if e["kind"] == "contact"]
    onset = stroke[touches[0]]
    assert len(touches) == 2 and abs(onset - 0.01) < 1e-9, touches
    assert np.allclose(grip, res["right_tip.contact"], atol=1e-12, rtol=1e-9)
    after = stroke > onset + 1e-9
    slope = grip[after][0] / (stroke[after][0] - onset)
    print(f"the pads touch the cylinder at {1e3 * onset:.3f} mm of stroke")
    print(f"grip stiffness just after: {slope:.1f} N/m (a cantilever's 3 EI/L^3: {3 * EI / LEAF**3:.1f})")
    print(f"grip at full stroke: {grip[-1]:.4f} N, the actuator's push {res['left_jaw.Fx'][-1]:.4f} N")
    print("  stroke mm   grip N")
    for s, g in list(zip(stroke[after], grip[after]))[::3]:
        print(f"  {1e3 * s:8.3f}  {g:8.4f}")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        import gmsm.plot
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(1e3 * stroke, grip, ".-", label="grip force")
    ax.plot(1e3 * stroke[after], 3 * EI / LEAF**3 * (stroke[after] - onset), ":", color="0.5", label="3 EI/L^3 from the touch")
    ax.axvline(1e3 * onset, color="0.6", linestyle="--", label="pads touch")
    ax.set_xlabel("stroke [mm]")
    ax.set_ylabel("grip force [N]")
    ax.legend()
    fig.savefig("gripper_grasp.png", dpi=120)
    full = gmsm.solve_static(gmsm.Scene.builtin("gripper_grasp"))
    gmsm.plot.static_shape(full, path="gripper_grasp_shape.png")


if __name__ == "__main__":
    main()
