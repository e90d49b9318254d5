"""Statistics of a stored campaign: percentiles of the per-run maxima per method (and per grade
and well profile), and plots of the error percentiles versus measured depth at the stations."""

import math

from .worker import ERRORS, MAXIMA

STATISTICS = (("median", 0.5), ("p95", 0.95), ("max", 1.0))
# The table's columns: the paper's quantities, whole run, and the horizontal error after the
# first connection (where M3's station updates act).
TABLE_COLUMNS = [
    ("max_inclination_deg", "incl deg"),
    ("max_toolface_deg", "toolface deg"),
    ("max_azimuth_deg", "azimuth deg"),
    ("max_vertical_m", "vertical m"),
    ("max_horizontal_m", "horiz m"),
    ("max_after_horizontal_m", "horiz m after 1st"),
]
PLOTTED = ["horizontal_m", "vertical_m", "inclination_deg", "toolface_deg", "azimuth_deg"]


def percentile(values, q):
    """Linear interpolation between order statistics, written exactly as `percentile` in
    src/montecarlo.rs (`v[lo] + (v[hi] − v[lo])·(pos − lo)`), so the campaign's median and p95
    equal `fogmwd simulate --runs` bit for bit. numpy's default method interpolates the same
    points but evaluates `b − (b − a)(1 − t)` for t ≥ 0.5, which can differ in the last bit."""
    if not values:
        return math.nan
    v = sorted(values, key=lambda x: (math.isnan(x), x))  # NaN last, as total_cmp
    pos = q * (len(v) - 1)
    lo, hi = math.floor(pos), math.ceil(pos)
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def _groups(rows, by):
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in by), []).append(r)
    return dict(sorted(groups.items()))


def summarize(table, by=("method_name",)):
    """{group: {"runs", "errors", column: {statistic: value}}} over the runs with status ok, for
    every max_* and max_after_* column; `group` is the tuple of the `by` columns."""
    rows = table.to_pylist()
    out = {}
    for key, group in _groups(rows, by).items():
        ok = [r for r in group if r["status"] == "ok"]
        entry = {"runs": len(ok), "errors": len(group) - len(ok)}
        for m in MAXIMA:
            for col in (f"max_{m}", f"max_after_{m}"):
                values = [r[col] for r in ok]
                entry[col] = {name: percentile(values, q) for name, q in STATISTICS}
        out[key] = entry
    return out


def _fmt(x):
    if isinstance(x, float) and (math.isnan(x) or abs(x) >= 1e5 or (x != 0 and abs(x) < 1e-3)):
        return f"{x:.3e}"
    return f"{x:.4g}"


def format_table(stats, by):
    """The statistics as a text table: one line per group, `median / p95 / max` per column."""
    head = [*by, "runs", "errors"] + [label for _, label in TABLE_COLUMNS]
    lines = []
    for key, entry in stats.items():
        cells = [str(k) for k in key] + [str(entry["runs"]), str(entry["errors"])]
        for col, _ in TABLE_COLUMNS:
            s = entry[col]
            cells.append(" / ".join(_fmt(s[name]) for name, _ in STATISTICS))
        lines.append(cells)
    widths = [max(len(h), *(len(c[i]) for c in lines)) if lines else len(h)
              for i, h in enumerate(head)]
    fmt = lambda cells: "  ".join(c.rjust(w) for c, w in zip(cells, widths))  # noqa: E731
    out = ["per-run maximum absolute errors: median / p95 / max over the runs", fmt(head)]
    out += [fmt(c) for c in lines]
    return "\n".join(out)


def depth_percentiles(rows, quantity):
    """(md, {statistic: [value per station]}) of |error| at the stations over `rows` (ok runs
    of one group). Runs of one profile share their stations; a run with fewer (a shorter one)
    contributes to the stations it has."""
    n = max((len(r["station_md_m"]) for r in rows), default=0)
    md, stats = [], {name: [] for name, _ in STATISTICS}
    for i in range(n):
        have = [r for r in rows if len(r["station_md_m"]) > i]
        md.append(percentile([r["station_md_m"][i] for r in have], 0.5))
        values = [abs(r[f"station_{quantity}"][i]) for r in have]
        for name, q in STATISTICS:
            stats[name].append(percentile(values, q))
    return md, stats


def plot_depth(table, folder, by=("method_name", "grade", "profile")):
    """One PNG per quantity: error percentiles versus measured depth, a colour per group
    (median solid, p95 dashed, max dotted). Returns the paths written."""
    import os

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(folder, exist_ok=True)
    rows = [r for r in table.to_pylist() if r["status"] == "ok"]
    groups = _groups(rows, by)
    styles = {"median": "-", "p95": "--", "max": ":"}
    paths = []
    for quantity in PLOTTED:
        fig, ax = plt.subplots(figsize=(9, 5.5))
        for i, (key, group) in enumerate(groups.items()):
            md, stats = depth_percentiles(group, quantity)
            if not md:
                continue
            colour = f"C{i % 10}"
            label = " ".join(str(k) for k in key)
            for name, _ in STATISTICS:
                ax.plot(md, stats[name], styles[name], color=colour, marker=".",
                        label=f"{label} {name}")
        unit = quantity.rsplit("_", 1)[1]
        ax.set_xlabel("measured depth drilled (m)")
        ax.set_ylabel(f"|{quantity.rsplit('_', 1)[0]} error| ({unit})")
        ax.set_title(f"{quantity.rsplit('_', 1)[0]} error at the stations: median, p95, max "
                     f"over {len(rows)} runs")
        ax.grid(True, alpha=0.3)
        if ax.lines:
            ax.legend(fontsize="small", ncol=2)
        path = os.path.join(folder, f"error_md_{quantity}.png")
        fig.tight_layout()
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)
    return paths


def as_json(stats, by):
    """The statistics as JSON-ready data: a list of {by columns…, runs, errors, columns}."""
    out = []
    for key, entry in stats.items():
        out.append({**dict(zip(by, key)), **entry})
    return out


__all__ = ["summarize", "format_table", "plot_depth", "percentile", "as_json", "ERRORS"]
