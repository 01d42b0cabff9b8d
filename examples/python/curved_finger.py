"""Shapes and loads (docs/guides/shapes-and-loads.md): a gripper's compliant finger, curved and
tapered, pressed by the object it holds.

The finger is a polypropylene strip 80 mm long, an arc of radius 0.12 m, tapering from 2 mm
thick at its clamped root to 1 mm at its tip (10 mm wide). The object pushes on its last 30 %:
a pressure of 8 N/m along the normal (0.19 N in all; a follower load, turning with the finger).
The finger is two links welded at its knuckle, each an arc of the same radius, each tapered,
so that the load covers the pad alone. A load path to the full pressure gives the grip's
force-deflection curve; the equilibrium at the end gives the stress along the finger
(`StaticResult.shape`) and the root's reaction.
With matplotlib, the deformed finger is drawn coloured by stress (finger.png).

Run: python examples/python/curved_finger.py
"""

import numpy as np

import gmsm

FINGER = """
[scene]
name = "finger"

[analysis]
kind = "static"
subintervals = 4

[materials.pp]
E = 1.5e9
rho = 905.0

[sections.root]
rectangle = { b = 0.010, t = 0.002 }

[sections.tip]
rectangle = { b = 0.010, t = 0.001 }

[[links]]
name = "base"
length = 0.056
material = "pp"
section = "root"
section_end = "middle"
start = [0.0, 0.0]
angle_deg = 90.0
radius = 0.12

[sections.middle]
rectangle = { b = 0.010, t = 0.0013 }

[[links]]
name = "pad"
length = 0.024
material = "pp"
section = "middle"
section_end = "tip"
start = [-0.012831245616, 0.053989425667]
angle_deg = 116.738030439438
radius = 0.12
pressure = -8.0

[[joints]]
name = "root"
kind = "ground"
ends = ["base.start"]
rotation = "clamped"

[[joints]]
name = "knuckle"
kind = "weld"
ends = ["base.end", "pad.start"]

[[joints]]
name = "tip"
kind = "free"
ends = ["pad.end"]

[[probes]]
name = "tip"
at = "pad.end"
quantities = ["dx", "dy", "psi"]

[[probes]]
name = "root"
at = "base.start"
quantities = ["moment", "stress"]
"""


def main():
    scene = gmsm.Scene.from_toml(FINGER)
    path = gmsm.path(scene, to=1.0)
    grip = np.hypot(path["tip.dx"], path["tip.dy"])
    print(f"{len(path)} points; the tip moves {grip[-1] * 1e3:.2f} mm under 8 N/m on its pad ({path.stop})")
    end = gmsm.solve_static(scene)
    peak = max(
        ((link, float(u), float(s)) for link in end.links for u, s in zip(end.shape(link)["u"], end.shape(link)["stress"])),
        key=lambda p: p[2],
    )
    print(f"largest stress {peak[2] / 1e6:.2f} MPa on {peak[0]} at u = {peak[1]:.3f} (root: {end['root.stress'] / 1e6:.2f} MPa)")
    print(f"root reaction {end.reactions['root']}")
    try:
        from gmsm import plot

        plot.static_shape(end, path="finger.png")
    except ImportError:
        pass
    return path, end


if __name__ == "__main__":
    main()
