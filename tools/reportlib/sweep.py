"""The HTML page of a binofeat-explore sweep: the results table, one plot per swept axis of
each figure (the bottleneck of every point marked), and Pareto fronts of fps against the FPGA
resources when the points report them."""
import json
import math
import os

from .common import Page, ReportError, attempt, plt, save

FIGURES = [("fps", "fps"), ("latency_p50_cycles", "latency p50 [cycles]"),
           ("latency_p99_cycles", "latency p99 [cycles]"), ("ddr.MBps", "DDR traffic [MB/s]")]
COSTS = [("resources.lut", "LUT"), ("resources.bram", "BRAM36"), ("resources.dsp", "DSP48"),
         ("resources.ff", "FF")]
MARKERS = "osD^v<>pP*hX"


def _num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def _axes(rows):
    """The swept keys: the columns between 'point' and 'exit_code'."""
    keys = list(rows[0].keys())
    return keys[1:keys.index("exit_code")] if "exit_code" in keys else []


ACCURACY = [("stereo_precision", "stereo precision"), ("trace_precision", "trace precision")]


def _figures(rows):
    return FIGURES + [f for f in ACCURACY if any(f[0] in r for r in rows)]


def plot_axis(rows, axis, out):
    others = [a for a in _axes(rows) if a != axis]
    figures = _figures(rows)
    fig, panels = plt.subplots(1, len(figures), figsize=(5 * len(figures), 4))
    bottlenecks = sorted({str(r.get("bottleneck")) for r in rows})
    for ax, (key, label) in zip(panels, figures):
        groups = {}
        for r in rows:
            groups.setdefault(tuple(str(r.get(o)) for o in others), []).append(r)
        for g, members in sorted(groups.items()):
            members.sort(key=lambda r: _num(r.get(axis)))
            xs = [_num(r.get(axis)) for r in members]
            ys = [_num(r.get(key)) for r in members]
            name = ", ".join(f"{o}={v}" for o, v in zip(others, g)) or None
            line, = ax.plot(xs, ys, "-", linewidth=1, label=name)
            for x, y, r in zip(xs, ys, members):
                b = str(r.get("bottleneck"))
                ax.plot(x, y, MARKERS[bottlenecks.index(b) % len(MARKERS)], color=line.get_color(),
                        markersize=7)
                if r.get("status") != "ok":
                    ax.annotate(str(r.get("status")), (x, y), fontsize=7, color="red")
        ax.set_xlabel(axis)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    handles = [plt.Line2D([], [], marker=MARKERS[i % len(MARKERS)], linestyle="", color="#444",
                          label=f"bottleneck {b}") for i, b in enumerate(bottlenecks)]
    fig.legend(handles=handles, loc="upper center", ncol=min(len(handles), 6), fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.9))
    save(fig, out)


def pareto(points):
    """The points no other point beats in both cost (lower) and fps (higher)."""
    front = []
    for c, f, r in sorted(points, key=lambda p: (p[0], -p[1])):
        if not front or f > front[-1][1]:
            front.append((c, f, r))
    return front


def plot_pareto(rows, out, figure="fps"):
    costs = [(k, l) for k, l in COSTS if any(not math.isnan(_num(r.get(k))) for r in rows)]
    if not costs:
        raise ReportError("no point reports resources")
    fig, panels = plt.subplots(1, len(costs), figsize=(5 * len(costs), 4), squeeze=False)
    for ax, (key, label) in zip(panels[0], costs):
        pts = [(_num(r.get(key)), _num(r.get(figure)), r) for r in rows
               if not math.isnan(_num(r.get(key))) and not math.isnan(_num(r.get(figure)))]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", color="#999", label="design points")
        front = pareto(pts)
        ax.plot([p[0] for p in front], [p[1] for p in front], "-o", color="#1f5fbf",
                label="Pareto front")
        for c, f, r in front:
            ax.annotate(r.get("point", "")[5:40], (c, f), fontsize=6)
        ax.set_xlabel(label)
        ax.set_ylabel(figure)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, out)


def cmd_sweep(d):
    path = os.path.join(d, "results.json")
    if not os.path.exists(path):
        raise ReportError(f"{path}: no such file (run binofeat-explore first)")
    with open(path) as f:
        rows = json.load(f)
    if not rows:
        raise ReportError(f"{path}: no points")
    axes = _axes(rows)
    page = Page(f"Sweep: {', '.join(axes)} ({len(rows)} points)")
    page.h2("Results")
    cols = ["point"] + axes + ["status", "fps", "bottleneck", "latency_p50_cycles",
                               "latency_p99_cycles", "ddr.MBps"]
    cols += [k for k, _ in COSTS if k in rows[0]]
    cols += [k for k in ("stereo_precision", "stereo_recall", "trace_precision", "trace_recall")
             if k in rows[0]]
    page.table(cols, [[r.get(c) for c in cols] for r in rows])
    for axis in axes:
        page.h2(f"Figures against {axis}")
        out = os.path.join(d, f"axis_{axis}.png")
        attempt(page, os.path.basename(out), lambda a=axis, o=out: (plot_axis(rows, a, o), page.picture(
            o, f"fps, latency and DDR traffic against {a}; one line per value of the other axes, "
               "the marker says which block was the bottleneck, a red label a point that did "
               "not finish ok.")))
    page.h2("Pareto fronts")
    out = os.path.join(d, "pareto.png")
    if any(not math.isnan(_num(r.get(k))) for r in rows for k, _ in COSTS):
        attempt(page, "pareto.png", lambda: (plot_pareto(rows, out), page.picture(
            out, "fps against each resource; the line joins the points no other point beats in "
                 "both.")))
        for key, label in ACCURACY:
            if any(key in r for r in rows):
                o = os.path.join(d, f"pareto_{key}.png")
                attempt(page, os.path.basename(o), lambda k=key, lb=label, o=o: (
                    plot_pareto(rows, o, k), page.picture(o, f"{lb} against each resource.")))
    else:
        page.note("No point reports FPGA resources (stats.json 'resources'): no Pareto fronts.")
    page.text("Every point's own folder (points/<name>/) holds its stats.json, CSVs and pcap; "
              "tools/report.py run points/<name> draws its report.")
    page.write(os.path.join(d, "index.html"))  # whole or not at all (common.write_whole)
    return page
