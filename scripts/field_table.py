#!/usr/bin/env python3
"""Regenerates docs/field-results.md: the survey under field effects (docs/field.md).

Three tables, each stamped with the commit and the exact commands (with their wall time):

- degradation: every field effect alone and all together, M3, M4 and M4 + smoother, horizontal,
  vertical and azimuth maxima (median and p95 over the seeds), with and without the estimator's
  field states;
- consistency: station NEES under the field preset against the 95 % chi-square interval;
- the listing's 1 sigma at TD beside the ISCWSA GYRO-MWD model for the same well (needs `welleng`,
  pinned in tests/requirements.txt: run with the test environment's Python to get it).

    .venv/bin/python scripts/field_table.py              # 100 seeds per row (long: see the stamp)
    .venv/bin/python scripts/field_table.py --runs 10    # a quick look
    python3 scripts/field_table.py --quick --out target/field.md  # a smoke run: 2 seeds, a short well
    .venv/bin/python scripts/field_table.py --keep target/field-runs  # rerun reuses finished runs
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from results import REPO, Runner, commit, load_after, made_at, nees_summary, sig, wall  # noqa: E402

EFFECTS = ("depth", "misalignment", "tortuosity", "vibration", "shocks", "rotation", "sensor-vibration")
METHODS = ("M3", "M4", "M4+smoother")
COLUMNS = (("horizontal_m", "H m"), ("vertical_m", "V m"), ("azimuth_deg", "A °"))


def cell(method: dict, key: str) -> str:
    return f"{sig(method[key])} ({sig(method['p95'][key])})"


def field_args(effect: str | None) -> list[str]:
    if effect is None:
        return ["--scenario", "ideal"]
    return ["--scenario", "field"] + ([] if effect == "all" else ["--field-effects", effect])


def section_degradation(run: Runner, runs: int, runs_alone: int) -> tuple[list[str], dict]:
    seeds = f"Seeds 1–{runs}" + (f" for the ideal hole and the preset with the states on; seeds 1–{runs_alone} for the other rows"
                                 if runs_alone != runs else "")
    lines = [
        "## Degradation: each effect alone and all together",
        "",
        f"{seeds}; median of the per-run maximum absolute error over the whole run, p95 in",
        "brackets. H: horizontal position, V: vertical position, A: azimuth. *States on*: the",
        "estimator's field states and robust aiding (docs/field.md, \"The estimator under field",
        "effects\"); *off*: today's ideal-hole filter on the same runs.",
        "",
        "| effect | field states | seeds | " + " | ".join(f"{m} {c}" for m in METHODS for _, c in COLUMNS) + " |",
        "|---|---|---|" + "---|" * (len(METHODS) * len(COLUMNS)),
    ]
    stamps, results = [], {}
    cases = [(None, "off")] + [(e, s) for e in EFFECTS + ("all",) for s in ("on", "off")]
    for effect, states in cases:
        # The headline rows (the ideal hole, the preset with the states on) get every seed.
        n = runs if effect is None or (effect == "all" and states == "on") else runs_alone
        data, stamp = run("simulate", "--runs", n, "--seed", 1, "--method", "m3,m4", "--smooth",
                          *field_args(effect), "--field-states", states, "--json")
        stamps.append(stamp)
        results[(effect, states)] = data["methods"]
        m = data["methods"]
        label = "none (ideal hole)" if effect is None else ("all (the field preset)" if effect == "all" else effect)
        lines.append(f"| {label} | {states} | 1–{n} | " + " | ".join(cell(m[name], key) for name in METHODS for key, _ in COLUMNS)
                     + " |")
    alone = [(e, results[(e, "on")]["M4+smoother"]["horizontal_m"]) for e in EFFECTS]
    worst = max(alone, key=lambda x: x[1])
    lines += [
        "",
        f"The effect that costs most alone (M4 + smoother, horizontal median, field states on): **{worst[0]}**, "
        f"{sig(worst[1])} m against {sig(results[(None, 'off')]['M4+smoother']['horizontal_m'])} m in the ideal hole.",
        "",
        "Commands: " + "; ".join(map(str, stamps)) + ".",
        "",
    ]
    return lines, results


def section_consistency(run: Runner, runs: int, runs_off: int) -> list[str]:
    lines = [
        "## Consistency under the field preset",
        "",
        "Every seed also draws its constant biases from their 1σ, the INS's initial error from P₀ and",
        "each pipe's tally error (`--consistency`). Average station NEES over the seeds (3 degrees of",
        "freedom each) against its 95 % χ² interval: the range over the stations and how many lie inside.",
        "",
        "| field states | seeds | method | interval | position NEES | attitude NEES |",
        "|---|---|---|---|---|---|",
    ]
    stamps = []
    for states, n in (("on", runs), ("off", runs_off)):
        data, stamp = run("simulate", "--runs", n, "--seed", 1, "--method", "m3,m4", "--smooth",
                          "--scenario", "field", "--field-states", states, "--consistency", "--json")
        stamps.append(stamp)
        for name in ("M3", "M4", "M4+smoother"):
            r = data["methods"][name]
            s = r["station_nees"][0]
            pos, att = nees_summary(r)
            lines.append(f"| {states} | 1–{n} | {name} | [{s['lower']:.2f}, {s['upper']:.2f}] | {pos} | {att} |")
    lines += ["", "Commands: " + "; ".join(map(str, stamps)) + ".", ""]
    return lines


def section_iscwsa(run: Runner) -> list[str]:
    lines = ["## 1σ at TD beside ISCWSA GYRO-MWD", ""]
    try:
        import numpy as np
        import welleng as we
    except ImportError:
        return lines + ["Not computed: `welleng` is not importable by this Python (run the script with",
                        "the test environment's, `.venv/bin/python`).", ""]
    lines += [
        "The definitive (M4 + smoother) and real-time (M3) listings' 1σ at TD, high side / lateral /",
        "along hole, beside welleng's GYRO-MWD model on the same stations (35° N, true azimuths).",
        "",
        "| hole | listing | FogMwd 1σ H / L / A m | GYRO-MWD 1σ H / L / A m | lateral ratio |",
        "|---|---|---|---|---|",
    ]
    stamps = []
    with tempfile.TemporaryDirectory() as tmp:
        for hole, fargs in (("ideal", field_args(None)), ("field preset", field_args("all"))):
            for name, margs in (("M4 definitive", ["--method", "m4"]), ("M3 real-time", ["--method", "m3", "--real-time"])):
                # Relative to the repository root (the runner's working directory), so the stamp
                # names no path outside it.
                rel = "target/field-listing.json"
                path = REPO / rel
                path.parent.mkdir(parents=True, exist_ok=True)
                _, stamp = run("survey", *margs, "--seed", 1, *fargs, "--json", rel, json_out=False)
                stamps.append(stamp)
                doc = json.loads(path.read_text())
                st = [s["station"] for s in doc["stations"]]
                tie = doc["tie_in"]
                # The standard well's tie-in angles (the listing does not repeat the tie-in).
                md = np.array([0.0] + [s["md_m"] for s in st])
                inc = np.array([20.0] + [s["inclination_deg"] for s in st])
                azi = np.array([180.0] + [s["azimuth_deg"] for s in st])
                header = we.survey.SurveyHeader(latitude=tie["latitude_deg"], longitude=tie["longitude_deg"],
                                                azi_reference="true")
                ref = np.sqrt(np.diag(we.survey.Survey(md=md, inc=inc, azi=azi, header=header,
                                                       error_model="GYRO-MWD").cov_hla[-1]))
                ours = np.sqrt(np.diag(np.asarray(st[-1]["covariance_hla_m2"])))
                lines.append(f"| {hole} | {name} | {' / '.join(f'{x:.3f}' for x in ours)} "
                             f"| {' / '.join(f'{x:.3f}' for x in ref)} | {ours[1] / ref[1]:.2f} |")
    lines += ["", "Commands: " + "; ".join(map(str, stamps)) + ".", ""]
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=100, help="seeds per row (default 100)")
    ap.add_argument("--runs-alone", type=int,
                    help="seeds per row other than the ideal hole and the preset with the states on (default: --runs)")
    ap.add_argument("--out", type=pathlib.Path, default=REPO / "docs" / "field-results.md")
    ap.add_argument("--quick", action="store_true", help="a smoke run: 2 seeds on the first two stands (710 s)")
    ap.add_argument("--fogmwd", type=pathlib.Path, default=REPO / "target" / "release" / "fogmwd")
    ap.add_argument("--keep", type=pathlib.Path,
                    help="keep each run's answer in this folder and reuse it when rerun with the same binary")
    args = ap.parse_args()
    if args.runs < 2:
        sys.exit(f"field_table: --runs must be at least 2 (percentiles over seeds); got {args.runs}")
    if not args.fogmwd.exists():
        sys.exit(f"field_table: no fogmwd binary at {args.fogmwd} (cargo build --release)")
    runs = 2 if args.quick else args.runs
    runs_alone = 2 if args.quick else (args.runs_alone or runs)
    if runs_alone < 2:
        sys.exit(f"field_table: --runs-alone must be at least 2; got {runs_alone}")
    run = Runner(args.fogmwd, ["--duration-s", "710"] if args.quick else [], keep=args.keep)
    started, load_before, stamp = time.monotonic(), load_after(), commit()
    print(f"field_table: {runs} seeds per row at {stamp}", file=sys.stderr)
    # The short ISCWSA comparison first, so that a failure there shows before the long runs.
    iscwsa = section_iscwsa(run)
    body, _ = section_degradation(run, runs, runs_alone)
    body += section_consistency(run, runs, runs_alone)
    body += iscwsa
    total = time.monotonic() - started
    head = [
        "# Results under field effects",
        "",
        "<!-- Generated by scripts/field_table.py; do not edit by hand: rerun it. -->",
        "",
        made_at(stamp, "scripts/field_table.py"
                + (" --quick" if args.quick else (f" --runs {runs}" if runs != 100 else "")
                   + (f" --runs-alone {runs_alone}" if runs_alone != runs else "")), total, load_before)
        + (f" {run.reused} of its {len(run.log)} runs were answers kept from an earlier run of the same"
           " binary (`--keep`); each command's own wall time is beside it." if run.reused else ""),
        "The effects, their parameters and sources: [field.md](field.md). The standard well (35° N,",
        "inclination 20° → 50°, 14 stands of 10 m); the ideal hole's figures are in",
        "[results.md](results.md).",
        "",
    ]
    args.out.write_text("\n".join(head + body).rstrip() + "\n")
    print(f"field_table: wrote {args.out} in {wall(total)}", file=sys.stderr)


if __name__ == "__main__":
    main()
