"""Bodies and drives (docs/guides/bodies-and-drives.md): how long must a flexible arm's move
take for its payload to stop ringing?

The shipped `robot_arm_payload_move`: an aluminium arm 1 m x 50 x 3 mm on an angle-driven hub,
a payload of 0.2 kg (and 2e-4 kg m^2) at its tip, turned 0.5 rad rest to rest by a cycloidal
move and then held. For each move duration and payload mass, the residual vibration (the tip's
largest deflection in the hub frame after the move) and the hub's peak drive torque (`hub.M`,
the reaction column of the angle drive). A cycloidal move's acceleration is one period of a
sine, whose spectrum vanishes at 2, 3, ... times its own frequency: a move lasting two or three
periods of the arm's first mode (from `gmsm.modes`, with that payload) leaves it nearly still,
one lasting one period rings it hardest.

Run: python examples/python/arm_move.py  (needs pandas: pip install "gmsm[sweep]")
"""

import numpy as np

import gmsm

SETTLE = 0.6  # s watched after the move


def residual(res, duration):
    after = res.t >= duration
    return float(np.abs(res["tip.y_local"][after]).max())


def main():
    base = gmsm.Scene.builtin("robot_arm_payload_move")
    rows = []
    for mass in (0.1, 0.2):
        # About the equilibrium at t = 0: the angle drive holds the hub, as after the move.
        first = gmsm.modes(base.with_values({"joints.payload.mass": mass}), 1).frequencies[0]
        print(f"payload {mass} kg: first mode {first:.3f} Hz (period {1 / first:.3f} s)")
        for duration in (0.5, 1 / first, 2 / first, 3 / first):
            scene = base.with_values(
                {
                    "joints.payload.mass": mass,
                    "inputs.move.duration": duration,
                    "analysis.t_end": duration + SETTLE,
                }
            )
            res = gmsm.Simulation(scene).run(progress=False, estimate_error=False)
            rows.append((mass, duration, residual(res, duration), float(np.abs(res["hub.M"]).max())))
    print(" mass [kg]  move [s]  residual [mm]  peak torque [N m]")
    for mass, duration, r, torque in rows:
        print(f"{mass:10.2f}  {duration:8.3f}  {r * 1e3:13.4f}  {torque:17.4f}")
    return rows


if __name__ == "__main__":
    main()
