"""Throughput of gmsm.sweep: a 200-case sweep of the aluminium slider crank (1.5 s simulated
each) on 1 and 2 workers, on threads and on a Dask LocalCluster of worker processes; cases per
second and the speed-up. The runs alternate (1, 2, 1, 2, ...) so that the machine's drift hits
both alike; the best of `--repeat` is reported.

    pip install "./python[dask]"
    python scripts/sweep_throughput.py [--cases 200] [--repeat 2]
"""

import argparse
import time
from concurrent.futures import ThreadPoolExecutor

import gmsm


def timed(scene, grid, executor):
    start = time.perf_counter()
    table = gmsm.sweep(scene, grid=grid, executor=executor)
    elapsed = time.perf_counter() - start
    assert (table["status"] == "ok").all(), table[table["status"] != "ok"]["message"].tolist()
    return len(table) / elapsed


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=200)
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    scene = gmsm.Scene.builtin("slider_crank").with_values({"analysis.t_end": 1.5})
    n = args.cases
    grid = {"materials.aluminium.E": [7e9 + 63e9 * k / (n - 1) for k in range(n)]}
    rates = {}
    for _ in range(args.repeat):
        for workers in (1, 2):
            with ThreadPoolExecutor(max_workers=workers) as pool:
                rates.setdefault(("threads", workers), []).append(timed(scene, grid, pool))
    try:
        import distributed
    except ImportError:
        distributed = None
    if distributed is not None:
        # One cluster at a time (an idle one's scheduler and nannies still take CPU), started
        # and warmed (gmsm imported in every worker) outside the timing.
        for _ in range(args.repeat):
            for w in (1, 2):
                with distributed.LocalCluster(n_workers=w, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=50) as cluster, distributed.Client(cluster) as client:
                    timed(scene, {"analysis.t_end": [0.01] * (2 * w)}, client.get_executor())
                    rates.setdefault(("dask", w), []).append(timed(scene, grid, client.get_executor()))
    print(f"{n} cases of the slider crank, 1.5 s each; best of {args.repeat}")
    print("| executor | 1 worker (cases/s) | 2 workers (cases/s) | speed-up |")
    print("|---|---|---|---|")
    for kind in ("threads", "dask"):
        if (kind, 1) in rates:
            one, two = max(rates[(kind, 1)]), max(rates[(kind, 2)])
            print(f"| {kind} | {one:.1f} | {two:.1f} | {two / one:.2f} |")


if __name__ == "__main__":
    main()
