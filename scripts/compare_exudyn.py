#!/usr/bin/env python3
"""gmsm against Exudyn at equal trajectory error: wall time of the solve against the largest
error over the run of one output, each code against its own finest run.

    python3 -m venv /tmp/exu && /tmp/exu/bin/pip install exudyn numpy matplotlib
    cargo build --release --bin gmsm
    /tmp/exu/bin/python scripts/compare_exudyn.py [--repeat 3] [--cases spin_up,slider_crank]
                                                  [--plot docs/figures/compare_exudyn.png]

Exudyn (https://github.com/jgerstmayr/EXUDYN, C++ core) is a tool here, never a dependency of
gmsm. Models and settings of the peer, as a user of it would write them:
- spin-up (Lan, Lee & Liou 2009 Example 2 Case 1, 0-15 s): ANCF Cable2D elements (axial and
  bending, no rotary inertia, like gmsm's stretching link), the root node's position fixed and
  its slope vector set to the hub direction (cos phi, sin phi) by two coordinate constraints
  whose offsets a pre-step function sets once per step (an offset user function, called at every
  Newton iteration, gave the same results to 2.5e-10 and was slower). Output: tip deflection in
  the hub frame.
- slider crank, aluminium (Example 3, 0-3 s): geometrically exact 2D beam elements (Simo-Reissner,
  with shear stiffness 5/6 G A and rotary inertia rho I; gmsm's links are inextensible
  Euler-Bernoulli), pins and the slider by coordinate constraints, the torque pulse set once per
  step. Output: slider x.
- strip pendulum (the shipped strip_pendulum, 0-2 s: aluminium 1 m x 20 x 2 mm, stretching,
  pinned, released horizontal under gravity): ANCF Cable2D elements (axial and bending, no
  rotary inertia: gmsm's stretching link), the root node's position fixed and its slope free,
  Exudyn's gravity on every element. Output: tip y.
- strip on a hub (the shipped hub_strip_move, 0-1.5 s: aluminium 0.5 m x 20 x 2 mm,
  stretching, a cycloidal quarter turn in 0.5 s, then held): ANCF Cable2D elements, the root
  clamped to the hub direction as for the spin-up. Output: tip deflection in the hub frame.
- four-bar (Example 4, the shipped scene's strips, 0-2 s): ANCF Cable2D elements; the clamps fix
  the end nodes' positions and slopes; each rigid 90-degree bracket sets equal positions and
  turns the slope by -90 degrees, by coordinate constraints. J3 is pushed 0.11 m in +x by a
  constraint in ten static steps, then the constraint is switched off. Exudyn's full Newton
  here. Its modified Newton stopped at t = 0.92 s with GE2D elements. GE2D elements converged
  slowly on this case: the end value was 0.104, 0.0925 and 0.0882 m with 8, 16 and 32 elements
  per link, against ANCF's 0.0869 and gmsm's 0.0868, and 64 failed. ANCF failed with 8
  elements at dt = 0.005 and 0.0025 and with 16 at 0.0025, so those settings are left out.
  Output: the coupler midpoint's x displacement.
Both codes: generalized-alpha with rho_inf = 0.9 (Exudyn's default, gmsm's advice for these
cases), fixed steps. Exudyn: sparse LU, its default modified Newton, relative tolerance 1e-8,
absolute 1e-6 (1e-10 fails the first step of the spin-up, which starts from rest). gmsm: its
release CLI, wall time of the solve as it reports it: plain runs with --no-estimate, and
extrapolated runs (analysis.extrapolate: the run's values Richardson-extrapolated with its error
estimate's companion runs at 2dt and at 2d, 2dt, which run on a second thread), whose wall time
lasts until the companions are done and whose time "on one core" adds up all three runs; and
runs extrapolated in space only (analysis.extrapolate = "space": companions at 2d and at 2dt,
one after the other on a second thread; wall time and time on one core likewise).
gmsm's references are extrapolated runs. Exudyn: wall time of SolveDynamic, single-threaded.
Model building and output writing are outside both.

The runs are interleaved (each round runs every setting of both codes once), and each setting's
best time over the rounds is kept, so the machine's drift hits both alike. The ratio column
compares a gmsm run with Exudyn's curve (log-log interpolation) at the same error.
"""

import argparse
import json
import math
import os
import pathlib
import subprocess
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]


# ---------------------------------------------------------------------------------------------
# gmsm, through its CLI


def gmsm_run(binary, scene, column, dt, d, n, extrapolated, t_end, out):
    """`d`: the RK4 step, or "default"; `n`: the subintervals, or "auto"; `extrapolated`: P, X,
    S or SH (below). Returns the times, the column, the wall time of the solve, its time on one
    core, and the RK4 step the run took: the same time twice for a run without companions
    (`--no-estimate`); for an extrapolated one (`analysis.extrapolate`, the run and its
    companions on a second thread) the wall time until the companions are done, and the run's
    plus the companions'."""
    n = f'"{n}"' if n == "auto" else n
    # d = "default": the scene gives none, and the run takes the step its march's rule gives.
    step = [] if d == "default" else ["--set", f"analysis.step={d}"]
    args = [binary, "run", scene, "-q", "-o", out, "--set", f"analysis.t_end={t_end}",
            "--set", f"analysis.dt={dt}"] + step + ["--set", f"analysis.subintervals={n}",
            "--set", 'analysis.integrator={kind="generalized_alpha",rho_inf=0.9}']
    # The march is named in every mode: the shifted march is the default since 2026-12-25, and
    # the rows before it (plain, extrapolated) were measured marched plain.
    plain = ["--set", 'analysis.march="plain"']
    args += {P: ["--no-estimate"] + plain, X: ["--set", "analysis.extrapolate=true"] + plain,
             S: ["--set", 'analysis.extrapolate="space"'] + plain,
             SH: ["--no-estimate", "--set", 'analysis.march="shifted"']}[extrapolated]
    subprocess.run(args, check=True, capture_output=True)
    r = json.loads(pathlib.Path(out).read_text())
    stats = r["stats"]
    if extrapolated == SH and stats["shifted_steps"] < stats["steps"]:
        # Past the shifted march's largest step (gmsm check prints it) a step is marched plain.
        raise RuntimeError(f"{scene} dt {dt} d {d}: {stats['steps'] - stats['shifted_steps']} steps marched plain")
    wall = one_core = stats["wall_time"]
    if extrapolated in (X, S):
        e = r["error_estimate"]
        if not e["extrapolated"]:
            raise RuntimeError(f"{scene} dt {dt} d {d}: not extrapolated: {e['notes']}")
        wall, one_core = e["wall_time"], one_core + e["companions_wall_time"]
    return np.array(r["data"]["t"]), np.array(r["data"][column]), wall, one_core, stats["rk4_step"]


# ---------------------------------------------------------------------------------------------
# Exudyn models


def exudyn_settings(exu, dt, t_end, modified_newton=True):
    s = exu.SimulationSettings()
    s.timeIntegration.newton.useModifiedNewton = modified_newton
    s.timeIntegration.numberOfSteps = int(round(t_end / dt))
    s.timeIntegration.endTime = t_end
    s.timeIntegration.generalizedAlpha.spectralRadius = 0.9
    s.timeIntegration.newton.relativeTolerance = 1e-8
    s.timeIntegration.newton.absoluteTolerance = 1e-6
    s.timeIntegration.adaptiveStep = False
    s.timeIntegration.verboseMode = 0
    s.solution.file.write = False
    s.solution.sensors.writePeriod = dt
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    return s


def new_system(exu):
    """A system, its container (which must outlive it) and a marker on a ground coordinate."""
    from exudyn.itemInterface import MarkerNodeCoordinate, NodePointGround

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=mbs.AddNode(NodePointGround()), coordinate=0))
    return sc, mbs, ground


def coordinate(mbs, node, k):
    """A marker on coordinate `k` of `node`."""
    from exudyn.itemInterface import MarkerNodeCoordinate

    return mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=k))


def solve_timed(exu, mbs, sensor, dt, t_end, modified_newton=True):
    """Runs the assembled system; the sensor's rows (t, then its values) and SolveDynamic's wall time."""
    s = exudyn_settings(exu, dt, t_end, modified_newton)
    start = time.perf_counter()
    mbs.SolveDynamic(s)
    wall = time.perf_counter() - start
    return mbs.GetSensorStoredData(sensor), wall


def spin_up_angle(t, ws=2.0, ts=15.0):
    if t < ts:
        return ws / ts * (t * t / 2 + (ts / (2 * math.pi)) ** 2 * (math.cos(2 * math.pi * t / ts) - 1))
    return ws * (t - ts / 2)


def hub_driven_cable(exu, L, E, rho, A, I, elements, angle, dt, t_end):
    """ANCF Cable2D elements from the origin along x, the root node's position fixed and its
    slope set to the hub direction (cos phi, sin phi), phi = angle(t), by two coordinate
    constraints whose offsets a pre-step function sets once per step (an offset user function,
    called at every Newton iteration, gave the same results to 2.5e-10 and was slower). Returns
    the times, the tip's deflection in the hub frame and SolveDynamic's wall time."""
    from exudyn.itemInterface import Cable2D, CoordinateConstraint, SensorNode
    from exudyn.beams import GenerateBeamElementsAlongLine

    sc, mbs, ground = new_system(exu)
    cable = Cable2D(physicsMassPerLength=rho * A, physicsBendingStiffness=E * I, physicsAxialStiffness=E * A)
    nodes = GenerateBeamElementsAlongLine(mbs, [0, 0, 0], [L, 0, 0], elements, cable,
                                          groundConstraintsStart=[True, True, False, False])["nodes"]
    slope = []  # the root's slope coordinates (displacements from the reference slope (1, 0))
    for k, value in ((2, lambda t: math.cos(angle(t)) - 1.0), (3, lambda t: math.sin(angle(t)))):
        m = coordinate(mbs, nodes[0], k)
        slope.append((mbs.AddObject(CoordinateConstraint(markerNumbers=[ground, m])), value))

    def pre_step(mbs, t):
        for c, value in slope:
            mbs.SetObjectParameter(c, "offset", value(t))
        return True

    mbs.SetPreStepUserFunction(pre_step)
    sensor = mbs.AddSensor(SensorNode(nodeNumber=nodes[-1], storeInternal=True, outputVariableType=exu.OutputVariableType.Position))
    mbs.Assemble()
    d, wall = solve_timed(exu, mbs, sensor, dt, t_end)
    phi = np.array([angle(t) for t in d[:, 0]])
    return d[:, 0], -np.sin(phi) * d[:, 1] + np.cos(phi) * d[:, 2], wall


def exudyn_spin_up(elements, dt, t_end):
    import exudyn as exu

    L, E, rho, A, I = 8.0, 6.895e10, 2766.67, 7.299e-5, 8.214e-9
    return hub_driven_cable(exu, L, E, rho, A, I, elements, spin_up_angle, dt, t_end)


def exudyn_strip_pendulum(elements, dt, t_end):
    """The shipped strip_pendulum: ANCF Cable2D (stretch, no rotary inertia), the root node's
    position fixed and its slope free (a pin), gravity on every element. Output: the tip's y."""
    import exudyn as exu
    from exudyn.itemInterface import Cable2D, SensorNode
    from exudyn.beams import GenerateBeamElementsAlongLine

    L, E, rho, b, t = 1.0, 70e9, 2700.0, 0.02, 0.002
    A, I = b * t, b * t**3 / 12
    sc, mbs, _ = new_system(exu)
    cable = Cable2D(physicsMassPerLength=rho * A, physicsBendingStiffness=E * I, physicsAxialStiffness=E * A)
    nodes = GenerateBeamElementsAlongLine(mbs, [0, 0, 0], [L, 0, 0], elements, cable, gravity=[0, -9.81, 0],
                                          groundConstraintsStart=[True, True, False, False])["nodes"]
    sensor = mbs.AddSensor(SensorNode(nodeNumber=nodes[-1], storeInternal=True, outputVariableType=exu.OutputVariableType.Position))
    mbs.Assemble()
    d, wall = solve_timed(exu, mbs, sensor, dt, t_end)
    return d[:, 0], d[:, 2], wall


def quarter_turn(t, amplitude=math.pi / 2, duration=0.5):
    """The cycloidal rest-to-rest move of hub_strip_move."""
    s = min(max(t / duration, 0.0), 1.0)
    return amplitude * (s - math.sin(2 * math.pi * s) / (2 * math.pi))


def exudyn_hub_strip(elements, dt, t_end):
    """The shipped hub_strip_move, clamped to the hub as the spin-up is. Output: the tip's
    deflection in the hub frame."""
    import exudyn as exu

    L, E, rho, b, t = 0.5, 70e9, 2700.0, 0.02, 0.002
    return hub_driven_cable(exu, L, E, rho, b * t, b * t**3 / 12, elements, quarter_turn, dt, t_end)


def exudyn_slider_crank(elements, dt, t_end):
    import exudyn as exu
    from exudyn.itemInterface import (CoordinateConstraint, LoadCoordinate, NodeRigidBody2D, ObjectBeamGeometricallyExact2D,
                                      SensorNode)

    E, rho, A, I, nu = 70e9, 2710.0, 7.225e-5, 4.350e-10, 0.33
    sc, mbs, ground = new_system(exu)

    def link(start, angle, length):
        c, s = math.cos(angle), math.sin(angle)
        at = [k * length / elements for k in range(elements + 1)]
        nodes = [mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[start[0] + c * a, start[1] + s * a, angle])) for a in at]
        for a, b in zip(nodes, nodes[1:]):
            mbs.AddObject(ObjectBeamGeometricallyExact2D(
                nodeNumbers=[a, b], length=length / elements, massPerLength=rho * A,
                crossSectionInertia=rho * I, bendingStiffness=E * I, axialStiffness=E * A,
                shearStiffness=5 / 6 * E / (2 * (1 + nu)) * A))
        return nodes

    crank = link((0.0, 0.0), 0.0, 0.2)
    rod = link((0.6, 0.0), math.pi, 0.4)  # from the slider back to the crank pin, as gmsm's scene

    for k in (0, 1):
        mbs.AddObject(CoordinateConstraint(markerNumbers=[ground, coordinate(mbs, crank[0], k)]))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[coordinate(mbs, crank[-1], k), coordinate(mbs, rod[-1], k)]))
    mbs.AddObject(CoordinateConstraint(markerNumbers=[ground, coordinate(mbs, rod[0], 1)]))
    torque = mbs.AddLoad(LoadCoordinate(markerNumber=coordinate(mbs, crank[0], 2), load=0.0))

    def pre_step(mbs, t):
        mbs.SetLoadParameter(torque, "load", 0.01 * math.sin(math.pi * t / 1.2) if t < 1.2 else 0.0)
        return True

    mbs.SetPreStepUserFunction(pre_step)
    sensor = mbs.AddSensor(SensorNode(nodeNumber=rod[0], storeInternal=True, outputVariableType=exu.OutputVariableType.Position))
    mbs.Assemble()
    d, wall = solve_timed(exu, mbs, sensor, dt, t_end)
    return d[:, 0], d[:, 1], wall


def exudyn_four_bar(elements, dt, t_end, push=0.11, load_steps=10):
    import exudyn as exu
    from exudyn.itemInterface import Cable2D, CoordinateConstraint, SensorNode
    from exudyn.beams import GenerateBeamElementsAlongLine

    E, rho = 206e9, 7850.0
    sc, mbs, ground = new_system(exu)

    def strip(b, h):
        A, I = b * h, b * h ** 3 / 12
        return Cable2D(physicsMassPerLength=rho * A, physicsBendingStiffness=E * I, physicsAxialStiffness=E * A)

    def line(start, end, section, **clamps):
        return GenerateBeamElementsAlongLine(mbs, start, end, elements, section, **clamps)["nodes"]

    clamp = [True] * 4
    left = line([0, 0, 0], [0, 0.5, 0], strip(0.025, 0.001), groundConstraintsStart=clamp)
    coupler = line([0, 0.5, 0], [0.4, 0.5, 0], strip(0.025, 0.002))
    right = line([0.4, 0.5, 0], [0.4, 0, 0], strip(0.025, 0.001), groundConstraintsEnd=clamp)

    def bracket(a, b):
        """Rigid 90-degree bracket: equal positions, and b's slope is a's turned by -90 degrees,
        (x', y') -> (y', -x') (on the coordinates, which are displacements from the reference)."""
        for k in (0, 1):
            mbs.AddObject(CoordinateConstraint(markerNumbers=[coordinate(mbs, a, k), coordinate(mbs, b, k)]))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[coordinate(mbs, a, 3), coordinate(mbs, b, 2)]))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[coordinate(mbs, a, 2), coordinate(mbs, b, 3)], factor1=-1.0))

    bracket(left[-1], coupler[0])
    bracket(coupler[-1], right[0])
    hold = mbs.AddObject(CoordinateConstraint(markerNumbers=[ground, coordinate(mbs, coupler[-1], 0)]))
    sensor = mbs.AddSensor(SensorNode(nodeNumber=coupler[elements // 2], storeInternal=True,
                                      outputVariableType=exu.OutputVariableType.Displacement))
    mbs.Assemble()
    static = exu.SimulationSettings()
    static.staticSolver.newton.relativeTolerance = 1e-9
    static.staticSolver.newton.absoluteTolerance = 1e-8
    static.solution.file.write = False
    static.staticSolver.verboseMode = 0
    for k in range(1, load_steps + 1):  # J3 pushed 11 cm in +x in steps, then released
        mbs.SetObjectParameter(hold, "offset", push * k / load_steps)
        mbs.SolveStatic(static, updateInitialValues=True)
    mbs.SetObjectParameter(hold, "activeConnector", False)
    d, wall = solve_timed(exu, mbs, sensor, dt, t_end, modified_newton=False)
    return d[:, 0], d[:, 1], wall


# ---------------------------------------------------------------------------------------------
# The cases: settings from coarse to fine, and each code's reference (its finest run). gmsm's
# settings: (dt, d, N, extrapolated); its references are extrapolated runs.

P, X, S = False, True, "space"  # plain, extrapolated, extrapolated in space only
SH = "shifted"  # no extrapolation, marched in the deviation from the predicted shape (analysis.march)
LABELS = {P: "gmsm", X: "gmsm, extrapolated", S: "gmsm, extrapolated in space", SH: "gmsm, shifted march"}
CASES = {
    "spin_up": dict(
        title="spin-up Case 1, 0-15 s, tip deflection in the hub frame [m]",
        t_end=15.0, column="tip.y_local",
        gmsm=[(0.02, 0.04, "auto", P), (0.01, 0.02, "auto", P), (0.01, 0.01, 20, P), (0.005, 0.01, 20, P),
              (0.005, 0.005, 20, P), (0.0025, 0.005, "auto", P),
              (0.04, 0.04, "auto", X), (0.02, 0.04, "auto", X), (0.02, 0.02, "auto", X), (0.01, 0.01, "auto", X),
              (0.005, 0.005, "auto", X),
              # Shifted, at lambda d = 0.3 (the rule of a scene without a step; this one gives
              # 0.005): lambda = 22 at dt = 0.005, growing as dt^(-1/2).
              (0.02, 0.02, "auto", SH), (0.01, 0.019, "auto", SH), (0.005, 0.0135, "auto", SH),
              (0.0025, 0.0095, "auto", SH)],
        gmsm_ref=(0.000625, 0.00125, 20, X),
        exudyn=exudyn_spin_up, exudyn_points=[(4, 0.02), (8, 0.02), (8, 0.01), (8, 0.005), (16, 0.0025), (16, 0.00125)],
        exudyn_ref=(32, 0.0003125), exudyn_label="ANCF Cable2D"),
    "slider_crank": dict(
        title="slider crank, aluminium, 0-3 s, slider x [m]",
        t_end=3.0, column="slider.x",
        gmsm=[(0.02, 0.05, "auto", P), (0.01, 0.05, "auto", P), (0.005, 0.05, "auto", P), (0.0025, 0.05, "auto", P),
              (0.00125, 0.025, "auto", P), (0.000625, 0.025, "auto", P),
              (0.02, 0.05, "auto", X), (0.01, 0.05, "auto", X), (0.005, 0.05, "auto", X), (0.0025, 0.05, "auto", X)],
        gmsm_ref=(0.0003125, 0.01, 20, X),
        exudyn=exudyn_slider_crank,
        exudyn_points=[(2, 0.01), (2, 0.008), (2, 0.004), (2, 0.002), (2, 0.001), (4, 0.0005), (4, 0.00025)],
        exudyn_ref=(8, 0.0000625), exudyn_label="GE2D beam"),
    "four_bar": dict(
        title="four-bar released from an 11 cm push, 0-2 s, coupler midpoint dx [m]",
        t_end=2.0, column="B.dx",
        # Since the start-up runs on grids as fine as the run's (docs/benchmarks.md), d = 0.01
        # holds down to dt = 0.00125 and 0.005 to 4e-4; below, the space error (growing as
        # d^4/dt^2) needs d = 0.0035 and less. Extrapolation gains little here: the release excites a
        # 22.5 Hz mode whose phase error at 2 dt is not yet asymptotic.
        gmsm=[(0.01, 0.01, "auto", P), (0.005, 0.01, "auto", P), (0.0025, 0.01, 20, P), (0.00125, 0.01, 20, P),
              (0.000625, 0.01, "auto", P), (0.0005, 0.005, "auto", P), (0.0004, 0.005, "auto", P),
              (0.0003125, 0.0035, "auto", P), (0.0003125, 0.0025, 20, P),
              (0.005, 0.005, 20, X), (0.00125, 0.01, 20, X), (0.000625, 0.005, 20, X),
              # Extrapolated in space only, at d with 2d within the RK4 resolution of the step
              # (lambda h <= 0.5 at 2d: d <= 0.0076 at dt = 3.125e-4, 0.0109 at 6.25e-4), and
              # finer as dt shrinks: what is left of the space error grows as lambda h |s|
              # (d = 0.005 at dt = 1.5625e-4: 8.9e-5, estimated 7.2e-5; d = 0.0025: 9.1e-6).
              (0.00125, 0.014, 20, S), (0.000625, 0.01, "auto", S), (0.0004, 0.006, "auto", S),
              (0.0003125, 0.006, "auto", S), (0.0003125, 0.005, "auto", S), (0.00025, 0.005, "auto", S),
              (0.0002, 0.003, "auto", S), (0.00015625, 0.0025, "auto", S),
              # Shifted, at lambda d = 0.3 (lambda = 8.2 at dt = 0.005), at most 0.02.
              (0.005, 0.02, "auto", SH), (0.00125, 0.018, "auto", SH), (0.000625, 0.0125, "auto", SH),
              (0.0003125, 0.009, "auto", SH), (0.00015625, 0.0064, "auto", SH)],
        # Extrapolated in space (its own estimate 3.7e-6); the extrapolated dt = 1.5625e-4,
        # d = 0.0025 run it replaced was 7.1e-6 from it.
        gmsm_ref=(0.000078125, 0.00125, "auto", S),
        exudyn=exudyn_four_bar,
        # Exudyn's reference: 64 elements stop (SolveDynamic terminated) at dt = 2e-4, 1.5625e-4
        # and 7.8125e-5; 48 run through. Its own error: halving dt from 1.5625e-4 moves the
        # 48-element run by 1.06e-5 (so about 3e-6 of time error left at 7.8125e-5); at
        # dt = 1.5625e-4, 24 and 32 elements are 8.8e-5 and 1.5e-5 from 48, an order near 6,
        # which leaves 48 elements about 1.5e-6 (4e-6 at order 4).
        exudyn_points=[(4, 0.0025), (8, 0.00125), (16, 0.00125), (32, 0.00125), (32, 0.000625), (32, 0.0003125),
                       (48, 0.0003125), (48, 0.00015625)],
        exudyn_ref=(48, 0.000078125), exudyn_label="ANCF Cable2D"),
    "strip_pendulum": dict(
        title="strip pendulum, stretching, released horizontal, 0-2 s, tip y [m]",
        t_end=2.0, column="tip.y",
        gmsm=[(0.004, 0.02, "auto", P), (0.002, 0.01, "auto", P), (0.001, 0.01, "auto", P), (0.0005, 0.005, "auto", P),
              (0.00025, 0.005, "auto", P), (0.000125, 0.0025, "auto", P),
              (0.002, 0.01, "auto", X), (0.001, 0.01, "auto", X), (0.0005, 0.005, "auto", X),
              (0.001, 0.01, "auto", S), (0.0005, 0.005, "auto", S), (0.00025, 0.004, "auto", S),
              # Shifted at lambda d <= 0.35 (gmsm check prints the largest step).
              (0.001, "default", "auto", SH), (0.0005, "default", "auto", SH),
              (0.00025, "default", "auto", SH), (0.000125, "default", "auto", SH)],
        # A plain reference: extrapolated in space at dt = 3.125e-5, d = 0.00125 it was 8.5e-5
        # off (its space error, growing as d^4/dt^2, was 1.2e-4 there: past what 2d extrapolates).
        # This one is 2.3e-6 from d = 0.00125 at its dt; its time error is about 1e-5 (the
        # release's error falls as dt^1.4 in both codes, so a reference costs).
        gmsm_ref=(0.0000625, 0.000625, "auto", P),
        exudyn=exudyn_strip_pendulum,
        exudyn_points=[(8, 0.002), (16, 0.001), (16, 0.0005), (32, 0.00025), (32, 0.000125)],
        exudyn_ref=(64, 0.00003125), exudyn_label="ANCF Cable2D"),
    "hub_strip_move": dict(
        title="strip on a hub, a quarter turn in 0.5 s, held, 0-1.5 s, tip deflection in the hub frame [m]",
        t_end=1.5, column="tip.y_local",
        gmsm=[(0.004, 0.02, "auto", P), (0.002, 0.01, "auto", P), (0.001, 0.01, "auto", P), (0.0005, 0.005, "auto", P),
              (0.00025, 0.005, "auto", P), (0.000125, 0.0025, "auto", P),
              (0.004, 0.02, "auto", X), (0.002, 0.01, "auto", X), (0.001, 0.01, "auto", X), (0.0005, 0.005, "auto", X),
              (0.001, "default", "auto", SH), (0.0005, "default", "auto", SH),
              (0.00025, "default", "auto", SH), (0.000125, "default", "auto", SH)],
        gmsm_ref=(0.00003125, 0.00125, "auto", X),
        exudyn=exudyn_hub_strip,
        exudyn_points=[(4, 0.002), (8, 0.001), (8, 0.0005), (16, 0.00025), (16, 0.000125)],
        exudyn_ref=(32, 0.00003125), exudyn_label="ANCF Cable2D"),
}


def max_error(t, v, t_ref, v_ref):
    """Largest |v - ref| at the run's instants (the reference's step divides the run's)."""
    return float(np.max(np.abs(v - np.interp(t, t_ref, v_ref))))


def equal_error_time(error, curve):
    """Wall time of the other code at `error`: log-log interpolation along the lower front of
    its (error, time) points (a point costlier than a more accurate one is dropped); None
    outside the front's range."""
    front = []
    for e, w in sorted(p for p in curve if p[0] > 0):
        if not front or w < front[-1][1]:
            front.append((e, w))
    for (e0, w0), (e1, w1) in zip(front, front[1:]):
        if e0 <= error <= e1:
            f = (math.log(error) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(w0) + f * (math.log(w1) - math.log(w0)))
    return None


def compare(name, case, binary, repeat, tmp):
    out = os.path.join(tmp, "run.json")
    col, t_end = case["column"], case["t_end"]
    t_g, v_g, _, _, _ = gmsm_run(binary, name, col, *case["gmsm_ref"], t_end, out)
    t_e, v_e, _ = case["exudyn"](*case["exudyn_ref"], t_end)
    gm = {p: [math.inf, None, math.inf, None] for p in case["gmsm"]}
    ex = {p: [math.inf, None] for p in case["exudyn_points"]}
    for _ in range(repeat):
        for k in range(max(len(gm), len(ex))):
            if k < len(case["gmsm"]):
                p = case["gmsm"][k]
                t, v, w, one, h = gmsm_run(binary, name, col, *p, t_end, out)
                gm[p] = [min(gm[p][0], w), max_error(t, v, t_g, v_g), min(gm[p][2], one), h]
            if k < len(case["exudyn_points"]):
                p = case["exudyn_points"][k]
                t, v, w = case["exudyn"](*p, t_end)
                ex[p] = [min(ex[p][0], w), max_error(t, v, t_e, v_e)]
    # How far apart the two models are: the references against each other.
    models_apart = max_error(t_g, v_g, t_e, v_e)
    return gm, ex, models_apart


def report(name, case, gm, ex, apart):
    dt, d, n, x = case["gmsm_ref"]
    how = {P: "plain", X: "extrapolated", S: "extrapolated in space", SH: "shifted march"}[x]
    lines = [f"#### {case['title']}", "",
             f"References: gmsm dt = {dt}, d = {d}, N = {n}, {how}; Exudyn {case['exudyn_ref'][0]} "
             f"{case['exudyn_label']} elements, dt = {case['exudyn_ref'][1]}. The two references differ by at most "
             f"{apart:.2e} (the models are not identical).", "",
             "| code | settings | max error | wall [s] | on one core [s] | Exudyn at equal error [s] | gmsm / Exudyn, wall | on one core |",
             "|---|---|---|---|---|---|---|---|"]
    curve = [(e, w) for w, e in ex.values()]
    for (dt, d, n, x), (w, e, one, h) in gm.items():
        d = f"{d}" if d != "default" else f"default, {h:.4f}"
        other = equal_error_time(e, curve)
        ratio = f"{w / other:.2f} | {one / other:.2f}" if other else "outside Exudyn's range |"
        at = f"{other:.3f}" if other else ""
        code = LABELS[x]
        lines.append(f"| {code} | dt {dt}, d {d}, N {n} | {e:.2e} | {w:.3f} | {one:.3f} | {at} | {ratio} |")
    for (n, dt), (w, e) in ex.items():
        lines.append(f"| Exudyn | {n} {case['exudyn_label']}, dt {dt} | {e:.2e} | {w:.3f} | {w:.3f} | | | |")
    slopes = [(LABELS[x], work_slope(sorted((v[1], v[0]) for p, v in gm.items() if p[3] == x)))
              for x in (P, X, S, SH)]
    slopes.append(("Exudyn", work_slope(sorted((e, w) for w, e in ex.values()))))
    said = ", ".join(f"{label} {s:.2f}" for label, s in slopes if s is not None)
    lines += ["", f"Wall time against error, least-squares slopes of log time on log error: {said}."]
    return "\n".join(lines) + "\n"


def work_slope(points):
    """The least-squares slope of log(time) against log(error) over (error, time) points: how
    the cost grows as the error is cut (the issue's goal: no faster than error^(-1/2)); None for
    fewer than two points."""
    pts = [(math.log(e), math.log(w)) for e, w in points if e > 0 and w > 0]
    if len(pts) < 2:
        return None
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sxx if sxx > 0 else None


def plot(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(results), figsize=(5.5 * len(results), 4.2), squeeze=False)
    for ax, (name, case, gm, ex, _) in zip(axes[0], results):
        curves = (("gmsm", [(v[1], v[0]) for p, v in gm.items() if p[3] is P], "o-"),
                  ("gmsm, extrapolated (on one core)", [(v[1], v[2]) for p, v in gm.items() if p[3] is X], "^-"),
                  ("gmsm, extrapolated in space (wall, companions on a 2nd core)",
                   [(v[1], v[0]) for p, v in gm.items() if p[3] == S], "v-"),
                  ("gmsm, shifted march", [(v[1], v[0]) for p, v in gm.items() if p[3] == SH], "D-"),
                  (f"Exudyn ({case['exudyn_label']})", [(v[1], v[0]) for v in ex.values()], "s--"))
        for label, pts, style in curves:
            if not pts:
                continue
            by_error = sorted(pts)
            slope = work_slope(by_error)
            if slope is not None:
                label = f"{label}, time ~ error^{slope:.2f}"
            ax.loglog([p[0] for p in by_error], [p[1] for p in by_error], style, label=label)
        ax.set_xlabel("largest error over the run [m]")
        ax.set_ylabel("wall time of the solve [s]")
        ax.set_title(case["title"], fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3, help="rounds; each setting's best time is kept")
    ap.add_argument("--cases", default=",".join(CASES), help="comma-separated: " + ", ".join(CASES))
    ap.add_argument("--bin", default=str(ROOT / "target" / "release" / "gmsm"))
    ap.add_argument("--plot", help="write the work-precision plot here (needs matplotlib)")
    a = ap.parse_args()
    import exudyn
    print(f"Exudyn {exudyn.__version__}; gmsm {a.bin}\n")
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in a.cases.split(","):
            case = CASES[name]
            gm, ex, apart = compare(name, case, a.bin, a.repeat, tmp)
            results.append((name, case, gm, ex, apart))
            print(report(name, case, gm, ex, apart), flush=True)
    if a.plot:
        plot(results, a.plot)
        print(f"wrote {a.plot}")


if __name__ == "__main__":
    main()
