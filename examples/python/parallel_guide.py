"""Design a compliant parallel guide: the walk of docs/guides/parallel-guide.md.

A stage on two spring-steel leaves must travel 2 mm under a 4 N actuator (a stiffness of
2000 N/m, within 2 %), with the leaves' stress below 250 MPa, in at most 70 mm of height, and
with as little parasitic (vertical) motion as can be had. The shipped scene `compliant_guide`
is the starting point; a sweep over leaf length and thickness finds the region, a secant on the
thickness hits the stiffness, and the chosen design is checked for its first natural frequency
and for its load path up to twice the force.

Run: python examples/python/parallel_guide.py  (needs pandas: pip install "gmsm[sweep]")
"""

import gmsm

FORCE = 4.0  # N, the actuator's
STROKE = 2e-3  # m
TARGET = FORCE / STROKE  # N/m
STRESS_LIMIT = 250e6  # Pa


def design(length: float, thickness: float) -> gmsm.Scene:
    """The guide with both leaves `length` long and `thickness` thick, pushed by FORCE."""
    return gmsm.Scene.builtin("compliant_guide").with_values(
        {
            "links.left.length": length,
            "links.right.length": length,
            "sections.leaf.rectangle.t": thickness,
            "joints.coupler.force.0": FORCE,
        }
    )


def study():
    """Leaf length 40-70 mm against thickness 0.3-0.6 mm: one static solve per case."""
    cases = [
        {"links.left.length": l * 1e-3, "links.right.length": l * 1e-3, "sections.leaf.rectangle.t": t * 1e-4}
        for l in (40, 50, 60, 70)
        for t in (3, 3.5, 4, 4.5, 5, 5.5, 6)
    ]
    table = gmsm.sweep(design(0.05, 5e-4), cases=cases)
    table["stiffness"] = FORCE / table["coupler.dx"]
    table["parasitic"] = table["coupler.dy"].abs()
    return table


def thickness_for_stiffness(length: float, t0: float, t1: float) -> float:
    """The thickness that gives TARGET at this length: a secant on the solved stiffness."""

    def miss(t):
        return FORCE / gmsm.solve_static(design(length, t))["coupler.dx"] - TARGET

    f0, f1 = miss(t0), miss(t1)
    for _ in range(20):
        t0, t1, f0 = t1, t1 - f1 * (t1 - t0) / (f1 - f0), f1
        f1 = miss(t1)
        if abs(f1) < 1e-6 * TARGET:
            break
    return t1


def main():
    table = study()
    columns = ["links.left.length", "sections.leaf.rectangle.t", "stiffness", "root.stress", "parasitic"]
    print(table[columns].to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    # Near the target and within the stress limit: the longest leaf has the least parasitic
    # motion (0.6 delta^2 / L) and the lowest stress.
    near = table[((table.stiffness / TARGET - 1).abs() < 0.3) & (table["root.stress"] < STRESS_LIMIT)]
    pick = near.loc[near["parasitic"].idxmin()]
    length = pick["links.left.length"]
    t = pick["sections.leaf.rectangle.t"]
    thickness = thickness_for_stiffness(length, t, t * 1.02)
    chosen = gmsm.solve_static(design(length, thickness))
    stiffness = FORCE / chosen["coupler.dx"]
    print(
        f"design: leaves {length * 1e3:.0f} mm x {thickness * 1e3:.4f} mm; stiffness {stiffness:.2f} N/m, "
        f"stroke {chosen['coupler.dx'] * 1e3:.4f} mm, stress {chosen['root.stress'] / 1e6:.1f} MPa, "
        f"parasitic {abs(chosen['coupler.dy']) * 1e6:.2f} um"
    )
    assert abs(stiffness / TARGET - 1) < 0.02 and chosen["root.stress"] < STRESS_LIMIT
    first = gmsm.modes(design(length, thickness), 1)
    print(f"first natural frequency {first.frequencies[0]:.2f} Hz ({first[0].kind}), unstable: {first.unstable}")
    path = gmsm.path(design(length, thickness), to=2.0)
    print(f"load path to twice the force: {len(path)} points, stable all along: {all(u == 0 for u in path.unstable)}")
    return length, thickness, stiffness


if __name__ == "__main__":
    main()
