"""A design study of the elastic four-bar (scenes/four_bar.toml): how does the coupler's lateral
drift, the largest |y| excursion of its midpoint B (bending shortens the legs; a linear model
shows none), change with the legs' thickness and the distance the coupler is pushed before it
is released? A 5 x 5 grid, run on every core (gmsm.sweep), drawn as a contour plot.

    pip install "./python[plot,sweep]"
    python examples/python/four_bar_study.py [out.png]

The same study on a Dask cluster: give gmsm.sweep an executor,
    from distributed import Client
    client = Client("tcp://scheduler:8786")     # or dask_jobqueue / SSHCluster, see docs/sweeps.md
    gmsm.sweep(scene, grid=grid, metrics=metrics, executor=client.get_executor())
"""

import sys

import gmsm

thickness = [0.0008, 0.0009, 0.001, 0.0011, 0.0012]  # m, the legs' (scene: 1 mm)
release = [0.03, 0.06, 0.09, 0.12, 0.15]  # m, J3 pushed along x (scene: 0.11 m)


def main(out="four_bar_study.png"):
    # rho_inf 0.8 (the scene's 0.9): at 1.2 mm and 15 cm the energy guard stops the run with
    # 0.9, which damps the highest modes too little there (the failed row says so).
    scene = gmsm.Scene.builtin("four_bar").with_values({"analysis.integrator.rho_inf": 0.8})
    grid = {"sections.leg.rectangle.t": thickness, "initial.hold.0.dx": release}
    metrics = {"drift_mm": lambda r: 1e3 * float(abs(r["B.dy"]).max())}
    table = gmsm.sweep(scene, grid=grid, metrics=metrics)
    failed = table[table["status"] != "ok"]
    if len(failed):
        print(failed[list(grid) + ["message"]].to_string())
    print(table[list(grid) + ["drift_mm", "B.dx.max", "wall_time"]].to_string(index=False))
    print(f"{len(table)} cases, {table['wall_time'].sum():.1f} s of runs")

    import matplotlib.pyplot as plt

    drift = table.pivot(index="sections.leg.rectangle.t", columns="initial.hold.0.dx", values="drift_mm")
    fig, ax = plt.subplots(figsize=(7, 5))
    levels = ax.contourf([1e2 * d for d in drift.columns], [1e3 * t for t in drift.index], drift.values, levels=12)
    fig.colorbar(levels, ax=ax, label="coupler lateral drift max |B.dy|, mm")
    ax.set_xlabel("release distance of J3, cm")
    ax.set_ylabel("leg thickness, mm")
    ax.set_title("elastic four-bar: lateral drift of the coupler midpoint")
    fig.savefig(out, dpi=120, bbox_inches="tight")
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:])
