"""How accurate is a run, and how much more accurate can the same work make it?

    pip install ./python
    python examples/python/extrapolated_run.py

The spin-up beam (paper Example 2, Case 1) over 0-15 s at coarse steps (dt = 0.01 s, d = 0.01),
run three ways:
1. plain, with its error estimate (the default: companion runs at 2 dt and at 2 d, 2 dt on a
   second thread);
2. extrapolated (analysis.extrapolate = true): the same three runs, their values combined into
   Richardson-extrapolated ones instead of an error;
3. a fine reference (dt / 8, d / 4, extrapolated too), to measure both against.
It prints each run's largest tip-deflection error over the run, the estimates (the run's own,
and the extrapolated values', from one more companion run at 4 dt), and the times.
"""

import numpy as np

import gmsm

COLUMN = "tip.y_local"


def run(scene, **values):
    return gmsm.Simulation(scene.with_values({f"analysis.{k}": v for k, v in values.items()})).run(progress=False)


def main():
    scene = gmsm.Scene.builtin("spin_up").with_values({
        "analysis.t_end": 15.0,
        "analysis.integrator": {"kind": "generalized_alpha", "rho_inf": 0.9},
        "analysis.subintervals": "auto",
    })
    dt, d = 0.01, 0.01
    fine = run(scene, dt=dt / 8, step=d / 4, extrapolate=True)
    plain = run(scene, dt=dt, step=d)
    extrapolated = run(scene, dt=dt, step=d, extrapolate=True)

    def error(res):
        return float(np.max(np.abs(res[COLUMN] - np.interp(res["t"], fine["t"], fine[COLUMN]))))

    est = plain.stats["error_estimate"]["columns"][COLUMN]
    print(f"spin-up 0-15 s, {COLUMN}, dt = {dt} s, d = {d}")
    print(f"  estimated error of the run        {est['space_max'] + est['time_max']:.2e} m")
    for name, res in (("plain run", plain), ("extrapolated run", extrapolated)):
        s, e = res.stats, res.stats["error_estimate"]
        print(f"  {name:<18} error {error(res):.2e} m   {e['wall_time']:.3f} s with its estimate "
              f"({s['wall_time']:.3f} s the run, {e['companions_wall_time']:.3f} s the companions)")
    x_est = extrapolated.stats["error_estimate"]["columns"][COLUMN]["extrapolated_max"]
    print(f"  estimated error of the extrapolated values {x_est:.2e} m (from one more run with 4 dt)")
    print(f"  extrapolated: {extrapolated.stats['error_estimate']['extrapolated']}")


if __name__ == "__main__":
    main()
