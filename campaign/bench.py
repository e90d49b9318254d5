"""Throughput benchmark (not a test): the same M3 grid on a 1-worker and a 2-worker LocalCluster
and through `fogmwd simulate --runs` (rayon on every core), in one run, as runs/s and ratios.

    .venv/bin/python campaign/bench.py [--runs 40] [--fmu target/fmu/FogMwd.fmu]
                                       [--fogmwd target/release/fogmwd]

Each campaign is timed from submission to the last stored row, on a cluster already started
(its start-up is printed beside); `simulate` is timed as a whole process (its trajectory is
generated once and shared by the runs, the FMU generates its own per run).
"""

import argparse
import os
import pathlib
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from campaign import grid as grid_mod  # noqa: E402
from campaign.runner import close_client, open_client, run_campaign  # noqa: E402
from campaign.store import Store  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=40)
    p.add_argument("--fmu", default=str(REPO / "target" / "fmu" / "FogMwd.fmu"))
    p.add_argument("--fogmwd", default=str(REPO / "target" / "release" / "fogmwd"))
    args = p.parse_args()
    from fmpy import read_model_description

    md = read_model_description(args.fmu)
    grid = grid_mod.parse({"seeds": {"first": 1, "count": args.runs}, "methods": ["M3"],
                           "step": 10.0}, md)
    runs = grid_mod.expand(grid)
    results = {}
    for workers in (1, 2):
        t0 = time.perf_counter()
        client = open_client(workers=workers)
        startup = time.perf_counter() - t0
        try:
            with tempfile.TemporaryDirectory() as out:
                t0 = time.perf_counter()
                n = run_campaign(runs, Store(out), args.fmu, client, progress=False)
                wall = time.perf_counter() - t0
                errors = sum(r["status"] != "ok" for r in Store(out).read().to_pylist())
        finally:
            close_client(client)
        assert n == len(runs) and errors == 0, (n, errors)
        results[f"campaign, {workers} worker{'s' * (workers > 1)}"] = wall
        print(f"campaign {workers} worker(s): {len(runs)} runs in {wall:.2f} s "
              f"({len(runs) / wall:.3f} runs/s; cluster start-up {startup:.1f} s)", flush=True)
    t0 = time.perf_counter()
    subprocess.run([args.fogmwd, "simulate", "--runs", str(args.runs), "--seed", "1",
                    "--method", "m3", "--json"], check=True, capture_output=True)
    wall = time.perf_counter() - t0
    results[f"fogmwd simulate --runs (rayon, {os.cpu_count()} cores)"] = wall
    print(f"simulate --runs: {args.runs} runs in {wall:.2f} s ({args.runs / wall:.3f} runs/s)")

    print(f"\n{'':<44}{'runs/s':>10}{'vs 1 worker':>14}{'vs rayon':>10}")
    one = results["campaign, 1 worker"]
    rayon = wall
    for name, t in results.items():
        print(f"{name:<44}{args.runs / t:>10.3f}{one / t:>14.2f}{rayon / t:>10.2f}")
    print(f"\nload average during the benchmark: {os.getloadavg()}")


if __name__ == "__main__":
    main()
