#!/usr/bin/env python3
"""Regenerates docs/results.md: every result table of the project, from the commands that make it.

Each table is stamped with the commit it was made at and the exact command (with its wall time);
nothing in docs/results.md is written by hand. Standard library only, so it runs with any
Python 3.11 beside a built `fogmwd` binary:

    bash scripts/results.sh                 # the full tables (100 seeds each; about an hour on 2 cores)
    bash scripts/results.sh --runs 10       # fewer seeds, for a quick look
    python3 scripts/results.py --quick --out target/results.md  # a smoke run (a short well, 2 seeds)

The figures in docs/figures/ are drawn by the same run (unless --no-figures).
"""

from __future__ import annotations

import argparse
import datetime
import hashlib
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[1]
LASERGYRO = "data/recorded-imu/lasergyro.imu"
KEYS = ("inclination_deg", "toolface_deg", "azimuth_deg", "east_m", "north_m", "vertical_m", "horizontal_m")


class Runner:
    """Runs `fogmwd` from the repository root and keeps each command's wall time.

    With `keep`, each JSON answer is also written there under a key of the binary's contents and
    the arguments, and read back instead of rerunning the same command with the same binary: a
    long regeneration stopped part-way (or failing at its end) does not redo what it finished.
    """

    def __init__(self, binary: pathlib.Path, well: list[str], keep: pathlib.Path | None = None):
        self.binary = binary
        self.well = well
        self.log: list[tuple[str, float]] = []
        self.keep = keep
        self.reused = 0
        self.binary_digest = hashlib.sha256(binary.read_bytes()).hexdigest() if keep else ""
        if keep:
            keep.mkdir(parents=True, exist_ok=True)

    def __call__(self, *args: object, json_out: bool = True, well: bool = True):
        argv = [str(a) for a in args] + (self.well if well else [])
        shown = "fogmwd " + " ".join(argv)
        kept = self._kept_path(argv) if json_out else None
        if kept is not None and kept.exists():
            record = json.loads(kept.read_text())
            print(f"  {shown} (kept, {wall(record['seconds'])})", file=sys.stderr, flush=True)
            self.log.append((shown, record["seconds"]))
            self.reused += 1
            return record["answer"], Stamp(shown, record["seconds"])
        print(f"  {shown}", file=sys.stderr, flush=True)
        start = time.monotonic()
        proc = subprocess.run([str(self.binary), *argv], cwd=REPO, capture_output=True, text=True)
        seconds = time.monotonic() - start
        if proc.returncode != 0:
            sys.exit(f"results: `{shown}` failed (exit {proc.returncode}):\n{proc.stderr}")
        self.log.append((shown, seconds))
        answer = json.loads(proc.stdout) if json_out else proc.stdout
        if kept is not None:
            kept.write_text(json.dumps({"command": shown, "seconds": seconds, "answer": answer}))
        return answer, Stamp(shown, seconds)

    def _kept_path(self, argv: list[str]) -> pathlib.Path | None:
        if self.keep is None:
            return None
        key = hashlib.sha256("\0".join([self.binary_digest, *argv]).encode()).hexdigest()[:32]
        return self.keep / f"{key}.json"


class Stamp:
    def __init__(self, command: str, seconds: float):
        self.command, self.seconds = command, seconds

    def __str__(self) -> str:
        return f"`{self.command}` ({wall(self.seconds)})"


def wall(seconds: float) -> str:
    m, s = divmod(round(seconds), 60)
    return f"{m} min {s} s" if m else f"{seconds:.1f} s"


def sig(x: float | None, digits: int = 3) -> str:
    """`digits` significant figures (one decimal from 100 up), without exponent."""
    if x is None:
        return "–"
    if x == 0:
        return "0"
    places = max(digits - 1 - int(_floor_log10(abs(x))), 1 if abs(x) >= 100 else 0)
    return f"{x:.{places}f}"


def sci(x: float) -> str:
    """Three significant figures in the 3.46e-4 form of the accelerometer columns."""
    mantissa, exponent = f"{x:.2e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def _floor_log10(x: float) -> int:
    import math

    return math.floor(math.log10(x))


def cell(method: dict, key: str) -> str:
    """Median (p95) of the per-run maxima."""
    return f"{sig(method[key])} ({sig(method['p95'][key])})"


def load_after() -> str:
    """The 1-minute load average, for the stamp."""
    return f"{os.getloadavg()[0]:.1f}"


def commit() -> str:
    head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True, text=True)
    if head.returncode != 0:
        return "unknown (not a git checkout)"
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=REPO,
                           capture_output=True, text=True).stdout.strip()
    return head.stdout.strip() + (" with uncommitted changes" if dirty else "")


def made_at(stamp: str, command: str, seconds: float, load_before: str) -> str:
    """The generated page's stamp: commit, date, the command, its wall time and the load."""
    return (f"Made at commit **{stamp}** on {datetime.date.today().isoformat()} by `{command}`, "
            f"{wall(seconds)} on {os.cpu_count()} cores (load average {load_before} before, "
            f"{load_after()} after).")


def nees_summary(method: dict) -> tuple[str, str]:
    """Range of the average station NEES and how many stations lie inside the 95 % interval."""
    rows = method["station_nees"]
    out = []
    for key in ("position", "attitude"):
        values = [r[key] for r in rows]
        inside = sum(r["lower"] <= r[key] <= r["upper"] for r in rows)
        out.append(f"{min(values):.2f}–{max(values):.2f}, {inside}/{len(rows)} inside")
    return out[0], out[1]


def section_paper(run: Runner, runs: int) -> tuple[list[str], dict]:
    data, stamp = run("simulate", "--runs", runs, "--seed", 1, "--smooth", "--json")
    m = data["methods"]
    lines = [
        "## The paper's set-up",
        "",
        f"{stamp}: seeds 1–{runs}, synthetic Table 3 noise plus the paper's fixed biases (FOG 0.2 °/h,",
        "accelerometer 1.0e-3 m/s²), the INS started at the truth, an exact pipe tally. Median of the",
        f"per-run maximum absolute error over the whole run, 95th percentile in brackets; the paper's",
        "Table 5/6 figure beside (one run).",
        "",
        "| method | inclination ° | toolface ° | azimuth ° | horizontal m | horizontal m after the 1st connection | paper: incl. ° / toolface ° / azimuth ° / horizontal m |",
        "|---|---|---|---|---|---|---|",
    ]
    for name in ("INS", "M1", "M2", "M3"):
        r = m[name]
        after = r["after_first_connection"]
        p = r.get("paper")
        paper = " / ".join(f"{p[k]:g}" for k in ("inclination_deg", "toolface_deg", "azimuth_deg", "horizontal_m")) if p else "–"
        lines.append(
            f"| {name} | {cell(r, 'inclination_deg')} | {cell(r, 'toolface_deg')} | {cell(r, 'azimuth_deg')} "
            f"| {cell(r, 'horizontal_m')} | {sig(after['horizontal_m'])} ({sig(r['p95']['after_first_connection']['horizontal_m'])}) | {paper} |"
        )
    # Seed-by-seed orderings of the horizontal maxima (the paper's M3 < M2 < M1).
    per = {name: [p["maxima"] for p in m[name]["per_run"]] for name in ("M1", "M2", "M3")}
    h = {name: [x["horizontal_m"] for x in per[name]] for name in per}
    ha = {name: [x["after_first_connection"]["horizontal_m"] for x in per[name]] for name in per}
    n = len(h["M3"])
    order = sum(a < b < c for a, b, c in zip(h["M3"], h["M2"], h["M1"]))
    below = sum(a < min(b, c) for a, b, c in zip(h["M3"], h["M2"], h["M1"]))
    below_after = sum(a < min(b, c) for a, b, c in zip(ha["M3"], ha["M2"], ha["M1"]))
    equal = sum(b == c for b, c in zip(h["M2"], h["M1"]))
    lines += [
        "",
        f"Seed by seed (horizontal maxima of the same run): M3 < M2 < M1 in {order} of {n} seeds over the whole run;",
        f"M3 below both in {below} of {n} (whole run) and {below_after} of {n} (after the first connection); M1's and",
        f"M2's whole-run maxima are equal (set in their shared free-inertial start, before the first connection) in {equal} of {n}.",
        "",
    ]
    return lines, data


def section_beyond(run: Runner, runs: int, paper_run: dict) -> list[str]:
    indexed, stamp = run("simulate", "--runs", runs, "--seed", 1, "--method", "m4", "--smooth",
                         "--toolface-index-deg", 180, "--json")
    m = paper_run["methods"]
    lines = [
        "## Beyond the paper: M4, the smoother, toolface indexing",
        "",
        "The same run as above (M3 and M4 rows, each also smoothed), and with the toolface indexed by",
        f"180° in every stop: {stamp}. Median (p95) of the per-run maxima over the whole run.",
        "",
        "| method | inclination ° | toolface ° | azimuth ° | horizontal m | vertical m |",
        "|---|---|---|---|---|---|",
    ]
    rows = [(k, m[k]) for k in ("M3", "M3+smoother", "M4", "M4+smoother")]
    rows += [(f"{k}, 180° indexing", indexed["methods"][k]) for k in ("M4", "M4+smoother")]
    for name, r in rows:
        lines.append(
            f"| {name} | {cell(r, 'inclination_deg')} | {cell(r, 'toolface_deg')} | {cell(r, 'azimuth_deg')} "
            f"| {cell(r, 'horizontal_m')} | {cell(r, 'vertical_m')} |"
        )
    md = paper_run["trajectory"]
    lines += [""]
    return lines


def section_consistency(run: Runner, runs: int) -> list[str]:
    lines = [
        "## Consistency",
        "",
        "Every seed draws its constant biases from their 1σ, the INS's initial error from P₀ and each",
        "pipe's tally error (`--consistency`). Average station NEES over the seeds (3 degrees of freedom",
        "each, position and attitude) against its 95 % χ² interval: the range over the stations, and at",
        "how many stations it lies inside the interval (above: over-confident; below: conservative).",
        "",
        "| tuning | method | interval | position NEES | attitude NEES |",
        "|---|---|---|---|---|",
    ]
    stamps = []
    for label, extra in (("told the tool (`--tune-to-tool`)", ["--tune-to-tool"]),
                         ("shipped (a vibrating tool)", [])):
        data, stamp = run("simulate", "--runs", runs, "--seed", 1, "--method", "m3,m4", "--smooth",
                          "--consistency", *extra, "--json")
        stamps.append(stamp)
        for name in ("M3", "M3+smoother", "M4", "M4+smoother"):
            r = data["methods"][name]
            s = r["station_nees"][0]
            pos, att = nees_summary(r)
            lines.append(f"| {label} | {name} | [{s['lower']:.2f}, {s['upper']:.2f}] | {pos} | {att} |")
    lines += ["", "Commands: " + "; ".join(map(str, stamps)) + ".", ""]
    return lines


def section_allan(run: Runner) -> list[str]:
    whole, s1 = run("allan", "--input", LASERGYRO, "--format", "psins", "--json", well=False)
    # Minutes 9-16, and the stretch from 600 s whose per-minute means agree on all six channels.
    calm9, s2 = run("allan", "--input", LASERGYRO, "--format", "psins", "--json", "--from-s", 540, "--to-s", 960,
                    well=False)
    calm, s3 = run("allan", "--input", LASERGYRO, "--format", "psins", "--json", "--from-s", 600, "--to-s", 960,
                   well=False)
    lines = [
        "## The recorded vehicle log through the Allan analysis",
        "",
        f"`{LASERGYRO}` (a ring-laser IMU on a standing vehicle; `data/recorded-imu/README.md`):",
        f"{s1}; {s2}; {s3}. The paper's Table 3 beside.",
        "",
        "| | ARW °/√h x / y / z | bias stability (30 s) °/h x / y / z | accel. bias stability (30 s) m/s² x / y / z |",
        "|---|---|---|---|",
    ]
    f = whole["figures"]
    t3_arw = [f"{f['gyro_' + a]['table3_arw_deg_per_sqrt_h']:g}" for a in "xyz"]
    t3_bs = [f"{f['gyro_' + a]['table3_bias_stability_1sigma_deg_per_h']:g}" for a in "xyz"]
    t3_acc = [sci(f["accel_" + a]["table3_noise_1sigma_m_s2"]) for a in "xyz"]
    lines.append(f"| Table 3 (accelerometers: the 1σ of the 100 Hz samples) | {' / '.join(t3_arw)} "
                 f"| {' / '.join(t3_bs)} | {' / '.join(t3_acc)} |")
    for label, d in (("whole record (1847 s)", whole), ("minutes 9–16 (540–960 s)", calm9),
                     ("600–960 s", calm)):
        f = d["figures"]
        gyro = [f[f"gyro_{a}"] for a in "xyz"]
        accel_bs = [sci(f["accel_" + a]["bias_stability_1sigma_m_s2"]) for a in "xyz"]
        lines.append(
            f"| {label} | {' / '.join(sig(g['arw_deg_per_sqrt_h']) for g in gyro)} "
            f"| {' / '.join(sig(g['bias_stability_1sigma_deg_per_h']) for g in gyro)} "
            f"| {' / '.join(accel_bs)} |"
        )
    lines += [
        "",
        "Platform motion dominates the whole record (the horizontal axes above all); σ(1 s) is inflated by",
        "it even in the calm stretch, so these ARW values are upper bounds for the sensors themselves.",
        "",
    ]
    return lines


def figures(run: Runner, out: pathlib.Path) -> list[str]:
    """The README's two pictures: error versus time (seed 1) and the plan view with ellipses."""
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        _, s1 = run("simulate", "--seed", 1, "--plot", f"{tmp}/simulate",
                    json_out=False)
        _, s2 = run("survey", "--method", "m4", "--seed", 1, "--plot", f"{tmp}/survey",
                    json_out=False)
        shutil.copy(f"{tmp}/simulate/error_horizontal.png", out / "error_horizontal.png")
        shutil.copy(f"{tmp}/survey/plan_view.png", out / "plan_view.png")
    # The commands as a reader runs them: the plot folder, not this run's temporary one.
    s1, s2 = (s.replace(tmp, "DIR") for s in (s1, s2))
    return ["## Figures", "", f"`docs/figures/error_horizontal.png`: {s1}.",
            f"`docs/figures/plan_view.png`: {s2}.", ""]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=100, help="seeds per Monte Carlo table (default 100)")
    ap.add_argument("--out", type=pathlib.Path, default=REPO / "docs" / "results.md")
    ap.add_argument("--figures-dir", type=pathlib.Path, default=REPO / "docs" / "figures")
    ap.add_argument("--no-figures", action="store_true", help="leave docs/figures/ as it is")
    ap.add_argument("--quick", action="store_true",
                    help="a smoke run: 2 seeds on the first two stands (710 s), figures not redrawn")
    ap.add_argument("--figures-only", action="store_true", help="redraw docs/figures/ and stop")
    ap.add_argument("--fogmwd", type=pathlib.Path, default=REPO / "target" / "release" / "fogmwd")
    args = ap.parse_args()
    if args.runs < 2:
        sys.exit("results: --runs must be at least 2 (percentiles over seeds); got {args.runs}")
    if not args.fogmwd.exists():
        sys.exit(f"results: no fogmwd binary at {args.fogmwd} (cargo build --release)")
    well = ["--duration-s", "710"] if args.quick else []
    runs = 2 if args.quick else args.runs
    run = Runner(args.fogmwd, well)
    if args.figures_only:
        print("\n".join(figures(run, args.figures_dir)))
        return
    started = time.monotonic()
    load_before = load_after()
    stamp = commit()
    print(f"results: {runs} seeds per table at {stamp}", file=sys.stderr)

    body: list[str] = []
    paper_lines, paper_run = section_paper(run, runs)
    body += paper_lines
    body += section_beyond(run, runs, paper_run)
    body += section_consistency(run, runs)
    body += section_allan(run)
    if not (args.no_figures or args.quick):
        body += figures(run, args.figures_dir)

    total = time.monotonic() - started
    head = [
        "# Results",
        "",
        "<!-- Generated by scripts/results.py; do not edit by hand: rerun `bash scripts/results.sh`. -->",
        "",
        made_at(stamp, "bash scripts/results.sh"
                + (" --quick" if args.quick else (f" --runs {runs}" if runs != 100 else "")), total, load_before),
        "Every table names the command that produced it and its wall time (wall times depend on what",
        "else the machine ran).",
        "How the methods work: [algorithms.md](algorithms.md). The standard well: 35° N, 116° E,",
        "inclination 20° → 50°, azimuth 180°, 2 m/min, a 60 s stop every 10 m stand, 5100 s, 142 m.",
        "",
    ]
    args.out.write_text("\n".join(head + body).rstrip() + "\n")
    print(f"results: wrote {args.out} in {wall(total)}", file=sys.stderr)


if __name__ == "__main__":
    main()
