"""`python -m campaign run GRID.toml --out DIR` and `python -m campaign summary DIR`.

Bad input (a grid key or value the FMU does not accept, a missing FMU or results folder) is one
line on stderr and exit code 2, never a traceback.
"""

import argparse
import json
import os
import pathlib
import sys
import time

from .grid import GridError

REPO = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_FMU = REPO / "target" / "fmu" / "FogMwd.fmu"


class UsageError(Exception):
    pass


def _model_description(fmu):
    from fmpy import read_model_description

    if not os.path.isfile(fmu):
        raise UsageError(f"FMU not found: {fmu} (build it with `cargo build --release && "
                         "./target/release/fogmwd fmu`, or give --fmu PATH)")
    try:
        return read_model_description(fmu)
    except Exception as e:  # noqa: BLE001 - any unreadable file is a usage error here
        raise UsageError(f"{fmu} is not a readable FMU: {e}") from None


def cmd_run(args):
    from . import grid as grid_mod
    from .runner import close_client, open_client, pending, run_campaign
    from .store import Store

    fmu = os.path.abspath(args.fmu)
    md = _model_description(fmu)
    grid = grid_mod.load(args.grid, md)
    runs = grid_mod.expand(grid)
    store = Store(args.out)
    todo = pending(runs, store, retry_errors=args.retry_errors)
    print(f"campaign: {len(runs)} runs in the grid, {len(runs) - len(todo)} already stored, "
          f"{len(todo)} to run", file=sys.stderr)
    if not todo:
        return 0
    started = time.monotonic()
    try:
        client = open_client(args.scheduler, args.workers)
    except (OSError, TimeoutError) as e:
        raise UsageError(f"cannot reach the Dask scheduler {args.scheduler}: {e}" if args.scheduler
                         else f"cannot start a LocalCluster: {e}") from None
    try:
        where = args.scheduler or f"a LocalCluster of {args.workers} worker process(es)"
        print(f"campaign: scheduling on {where}", file=sys.stderr)
        written = run_campaign(todo, store, fmu, client, retries=args.retries,
                               batch=args.batch, progress=not args.quiet)
    finally:
        close_client(client)
    status = store.status_by_key()
    errors = sum(1 for r in todo if status.get(r["run_key"]) != "ok")
    print(f"campaign: {written} rows written to {store.folder} in "
          f"{time.monotonic() - started:.1f} s, {errors} errors", file=sys.stderr)
    return 0


def cmd_summary(args):
    from .store import Store
    from .summary import as_json, format_table, plot_depth, summarize

    if not os.path.isdir(args.results):
        raise UsageError(f"results folder not found: {args.results}")
    store = Store(args.results)
    table = store.read()
    if table.num_rows == 0:
        raise UsageError(f"no results stored in {args.results}")
    by = tuple(args.by.split(","))
    allowed = {"method_name", "grade", "profile", "seed"}
    bad = [b for b in by if b not in allowed]
    if bad:
        raise UsageError(f"--by {args.by}: unknown column(s) {', '.join(bad)} "
                         f"(accepted: {', '.join(sorted(allowed))})")
    stats = summarize(table, by)
    if args.json:
        print(json.dumps(as_json(stats, by), indent=1))
    else:
        print(format_table(stats, by))
        errors = [r for r in table.to_pylist() if r["status"] != "ok"]
        for r in errors[:10]:
            print(f"error: {r['method_name']} seed {r['seed']} {r['grade']}/{r['profile']}: "
                  f"{r['error']}")
        if len(errors) > 10:
            print(f"… and {len(errors) - 10} more error rows")
    if args.plots:
        for path in plot_depth(table, args.plots):
            print(f"campaign: wrote {path}", file=sys.stderr)
    return 0


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m campaign",
                                description="FogMwd survey campaigns on Dask (see docs/campaigns.md)")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a grid, storing one Parquet row per run")
    r.add_argument("grid", help="grid file (TOML)")
    r.add_argument("--out", required=True, help="results folder (Parquet parts)")
    r.add_argument("--fmu", default=str(DEFAULT_FMU), help=f"the FMU (default {DEFAULT_FMU})")
    r.add_argument("--workers", type=int, default=2,
                   help="LocalCluster worker processes, one thread each (default 2)")
    r.add_argument("--scheduler", help="address of an existing Dask scheduler, e.g. "
                   "tcp://10.0.0.5:8786 (then --workers is ignored)")
    r.add_argument("--retries", type=int, default=2,
                   help="resubmissions of a task that failed (e.g. its worker died; default 2)")
    r.add_argument("--batch", type=int, default=50,
                   help="rows per Parquet part, at most (a part is also written every 30 s; default 50)")
    r.add_argument("--retry-errors", action="store_true",
                   help="run again the runs stored with status error")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    s = sub.add_parser("summary", help="percentile table and error-versus-depth plots")
    s.add_argument("results", help="results folder")
    s.add_argument("--by", default="method_name,grade,profile",
                   help="grouping columns (default method_name,grade,profile)")
    s.add_argument("--plots", help="folder for error_md_*.png")
    s.add_argument("--json", action="store_true", help="print the statistics as JSON")
    args = p.parse_args(argv)
    if args.command == "run" and args.workers < 1:
        p.error("--workers: at least 1")
    if args.command == "run" and args.batch < 1:
        p.error("--batch: at least 1")
    try:
        return cmd_run(args) if args.command == "run" else cmd_summary(args)
    except (GridError, UsageError) as e:
        print(f"campaign: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\ncampaign: interrupted; the rows received so far are stored, rerun to resume",
              file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
