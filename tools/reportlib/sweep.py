"""The HTML page of a binofeat-explore sweep (`report.py sweep DIR [--reports]`): the answer to
the sweep's question at the top, the results table (status, losses and reason of every point,
colour-coded), one picture per swept axis with every figure against it, and Pareto fronts of
fps against the FPGA resources. Degraded and failed points are marked in every picture and kept
out of the fronts. Format of results.json and the page: docs/report.md."""
import html
import json
import math
import os
import re
import urllib.parse

from .common import Page, ReportError, attempt, plt, read_json, save

FIGURES = [("fps", "fps"), ("latency_p50_cycles", "latency p50"),
           ("latency_p99_cycles", "latency p99"), ("ddr.MBps", "DDR traffic [MB/s]")]
ACCURACY = [("stereo_precision", "stereo precision"), ("trace_precision", "trace precision")]
COSTS = [("resources.lut", "LUT"), ("resources.bram", "BRAM36"), ("resources.dsp", "DSP48"),
         ("resources.ff", "FF")]
MARKERS = "osD^v<>pP*h"
LINE_COLOURS = ["#1f5fbf", "#e07b00", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf",
                "#bcbd22", "#393b79", "#637939"]

# Status -> colour class. ok: finished and lost nothing; warn: finished but lost data; bad: the
# design point does not work or its run failed; none: no verdict (stopped, not converged).
STATUS_CLASS = {"ok": "ok", "degraded": "warn", "failed": "bad", "unsustainable": "bad",
                "stalled": "bad", "interrupted": "none", "unconverged": "none"}
LEGEND = [("ok", "ok: finished, nothing lost"),
          ("warn", "degraded: finished but lost data (the drops columns say what)"),
          ("bad", "failed / unsustainable / stalled: the point does not work"),
          ("none", "interrupted / unconverged / other: no verdict")]
CLASS_COLOUR = {"ok": "#2e8b2e", "warn": "#d98c00", "bad": "#c62828", "none": "#888888"}

CSS = """body{max-width:1400px;font-size:14px}
.answer{border:2px solid #2e8b2e;background:#eef8ee;padding:6px 10px;margin:.5em 0}
.answer.none{border-color:#c62828;background:#fdeeee}.answer.unasked{border-color:#999;
background:#f4f4f4}.answer b{font-size:1.1em}
.tablebox{max-height:75vh;overflow:auto;border:1px solid #bbb;margin:.5em 0}
.tablebox table{margin:0;font-size:12px;border-collapse:separate;border-spacing:0}
.tablebox th,.tablebox td{border:0;border-right:1px solid #ccc;border-bottom:1px solid #ccc;
padding:2px 5px}.tablebox thead th{position:sticky;top:0;z-index:2;background:#e8e8e8;
vertical-align:bottom;font-size:11.5px;border-bottom:2px solid #999}
.tablebox td{white-space:nowrap}.tablebox td.reason{white-space:normal;min-width:10em;
max-width:17em}.tablebox td.pt{white-space:normal;max-width:15em}
td.num{text-align:right;font-family:monospace}td.na{color:#999;text-align:center}
.ok{background:#cdebcd}.warn{background:#ffd98a}.bad{background:#f3b3b3}.none{background:#dadada}
td.loss{background:#ffe8b3}td.miss{color:#b00000;font-weight:bold}
tr.best td{font-weight:bold}tr.best td.pt{box-shadow:inset 5px 0 #1f5fbf}
.legend span{display:inline-block;padding:1px 6px;margin:0 6px 2px 0;border:1px solid #aaa}
.small{font-size:12px;color:#555}"""


def _num(v):
    if isinstance(v, bool):
        return float(v)
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def _ok(v):
    return not math.isnan(_num(v))


def status_class(row):
    return STATUS_CLASS.get(str(row.get("status")), "none")



class Sweep:
    """results.json in either shape: the old plain array of rows, or an object with 'points',
    'goals', 'minimize', 'answer' and 'answer_reason'."""

    def __init__(self, d):
        path = os.path.join(d, "results.json")
        data = read_json(path, "no such file (run binofeat-explore first)")
        if isinstance(data, dict):
            rows = data.get("points")
            meta = data
        else:
            rows, meta = data, {}
        if not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
            raise ReportError(f"{path}: neither a list of rows nor an object with 'points'")
        if not rows:
            raise ReportError(f"{path}: no points")
        self.dir, self.rows, self.shape = d, rows, "object" if meta else "array"
        self.minimize = meta.get("minimize")
        self.answer = meta.get("answer") if isinstance(meta.get("answer"), dict) else None
        self.answer_reason = meta.get("answer_reason")
        keys = list(rows[0].keys())
        self.axes = meta.get("axes") or (keys[1:keys.index("exit_code")]
                                         if "exit_code" in keys else [])
        self.columns = []
        for r in rows:
            self.columns += [k for k in r if k not in self.columns]
        self.mhz = {r.get("point"): clock_mhz(d, r) for r in rows}
        self.goals = [Goal(g, self.columns) for g in meta.get("goals") or []]

    def point_dir(self, row):
        return os.path.join(self.dir, "points", str(row.get("point")))

    def answer_name(self):
        return self.answer.get("point") if self.answer else None


def clock_mhz(d, row):
    """The PL clock of a point: its row (when swept or reported), else its config.cfg, else
    its stats.json config; None when none says."""
    for k in ("soc.pl_clock_mhz", "pl_clock_mhz"):
        if _ok(row.get(k)) and _num(row.get(k)) > 0:
            return _num(row.get(k))
    pdir = os.path.join(d, "points", str(row.get("point")))
    try:
        with open(os.path.join(pdir, "config.cfg")) as f:
            for line in f:
                m = re.match(r"\s*soc\.pl_clock_mhz\s*=\s*([-\d.eE+]+)", line)
                if m and float(m.group(1)) > 0:
                    return float(m.group(1))
    except (OSError, ValueError):
        pass
    try:
        with open(os.path.join(pdir, "stats.json")) as f:
            v = _num(json.load(f).get("config", {}).get("soc.pl_clock_mhz"))
        return v if v > 0 else None
    except (OSError, ValueError, AttributeError):
        return None


GOAL_RE = re.compile(r"^\s*([A-Za-z0-9_.\[\]-]+)\s*(>=|<=|==|!=|>|<|=)\s*"
                     r"([-+]?[\d.]+(?:[eE][-+]?\d+)?)\s*$")


class Goal:
    """One goal: the text 'FIGURE OP NUMBER' or binofeat-explore's object {"goal", "figure",
    "op", "value"}. FIGURE is a results column; 'latency_cycles.pNN' is read as the column
    latency_pNN_cycles when the table has it (the same figure, drawn in the same panel)."""

    def __init__(self, g, columns=()):
        if isinstance(g, dict):
            self.text = str(g.get("goal") or f"{g.get('figure')}{g.get('op')}{g.get('value')}")
            fig, op, value = g.get("figure"), g.get("op"), _num(g.get("value"))
            ok = fig and op in (">=", "<=", ">", "<", "==", "=", "!=") and _ok(value)
            self.figure, self.op, self.value = (fig, op, value) if ok else (None, None, None)
        else:
            self.text = str(g)
            m = GOAL_RE.match(self.text)
            self.figure, self.op, self.value = (None, None, None) if not m else \
                (m.group(1), m.group(2), float(m.group(3)))
        if self.figure:
            lm = re.fullmatch(r"latency_cycles\.(p\d+|mean|min|max)", self.figure)
            if lm and (f"latency_{lm.group(1)}_cycles" in columns or not columns):
                self.figure = f"latency_{lm.group(1)}_cycles"

    def met(self, v):
        v = _num(v)
        if self.op is None or math.isnan(v):
            return None
        return {">=": v >= self.value, "<=": v <= self.value, ">": v > self.value,
                "<": v < self.value, "==": v == self.value, "=": v == self.value,
                "!=": v != self.value}[self.op]



def column_format(key, values, plain=False):
    """A format function for every value of one column; plain: no thousands separator (swept
    values, written as in the point names)."""
    nums = [_num(v) for v in values if _ok(v) and not isinstance(v, bool)]
    texts = [v for v in values if v is not None and not _ok(v) and v != ""]
    if not nums or texts or any(isinstance(v, bool) for v in values):
        return lambda v: "n/a" if v is None or v == "" else str(v).lower() \
            if isinstance(v, bool) else str(v)
    integral = all(x == int(x) for x in nums)
    if key in ("fps", "exit_fps"):
        spec = ",.2f"
    elif key.endswith("_cycles") or is_latency(key):
        spec = ",.0f"
    elif key == "ddr.MBps":
        spec = ",.1f"
    elif key.startswith(("utilisation.", "ddr.utilisation", "ddr.efficiency")) or \
            key.endswith(("_precision", "_recall")):
        spec = ".3f"
    elif integral:
        spec = ",.0f"
    else:
        for dec in range(1, 5):  # the fewest decimals that show every value as it is
            if all(abs(round(x, dec) - x) <= 1e-9 * max(1.0, abs(x)) for x in nums):
                break
        else:
            big = max(abs(x) for x in nums) or 1.0
            dec = min(4, max(0, 3 - int(math.floor(math.log10(big)))))
        spec = f",.{dec}f"
    if plain:
        spec = spec.replace(",", "")
    return lambda v: format(_num(v), spec) if _ok(v) else "n/a"


def _breakable(name):
    """A column or point name that may wrap after '.', '_' and ','."""
    return re.sub(r"([._,])", r"\1<wbr>", html.escape(str(name)))



def loss_columns(sw):
    """Every loss column (drops.*, lost.*, losses.*) that is non-zero at some point."""
    return [c for c in sw.columns if re.match(r"(drops|lost|losses)\.", c)
            and any(_ok(r.get(c)) and _num(r.get(c)) != 0 for r in sw.rows)]


def table_columns(sw):
    cols = ["point"] + sw.axes + ["status", "reason"] + loss_columns(sw)
    cols += ["fps", "bottleneck", "latency_p50_cycles", "latency_p99_cycles", "ddr.MBps"]
    cols += [k for k, _ in COSTS if k in sw.columns]
    cols += [k for k in ("stereo_precision", "stereo_recall", "trace_precision", "trace_recall")
             if k in sw.columns]
    for g in sw.goals:
        if g.figure in sw.columns and g.figure not in cols:
            cols.append(g.figure)
    if sw.minimize in sw.columns and sw.minimize not in cols:
        cols.append(sw.minimize)
    return [c for c in cols if c in sw.columns or c == "point"]


def header_label(c):
    return {"latency_p50_cycles": "latency p50 [cycles]", "latency_p99_cycles":
            "latency p99 [cycles]", "ddr.MBps": "DDR [MB/s]"}.get(c, c)


def point_links(sw, row):
    name = str(row.get("point"))
    href = "points/" + urllib.parse.quote(name, safe="=,.-_+") + "/"
    pdir = sw.point_dir(row)
    star = "&#9733; " if name == sw.answer_name() else ""
    if not os.path.isdir(pdir):
        return f"{star}{_breakable(name)}"
    out = f'{star}<a href="{html.escape(href)}">{_breakable(name)}</a>'
    if os.path.isfile(os.path.join(pdir, "report.html")):
        out += f' <a class="small" href="{html.escape(href)}report.html">[report]</a>'
    return out


def results_table(sw):
    cols = table_columns(sw)
    losses = set(loss_columns(sw))
    fmt = {c: column_format(c, [r.get(c) for r in sw.rows], c in sw.axes) for c in cols
           if c != "point"}
    goals = {}
    for g in sw.goals:
        goals.setdefault(g.figure, []).append(g)
    head = "".join(f"<th>{_breakable(header_label(c))}</th>" for c in cols)
    body = []
    for r in sw.rows:
        cls = status_class(r)
        tds = []
        for c in cols:
            v = r.get(c)
            if c == "point":
                tds.append(f'<td class="pt">{point_links(sw, r)}</td>')
                continue
            text = fmt[c](v)
            classes, title = [], ""
            if c == "status":
                classes.append(cls)
            elif c == "reason":
                classes.append("reason")
                if cls != "ok":
                    classes.append(cls)
            elif _ok(v) and not isinstance(v, bool):
                classes.append("num")
            if text == "n/a":
                classes = ["na"]
            if c in losses and _num(v) != 0 and _ok(v):
                classes.append("loss")
            missed = [g.text for g in goals.get(c, []) if g.met(v) is False]
            if missed:
                classes.append("miss")
                title = f' title="misses {html.escape(", ".join(missed))}"'
            cell = _breakable(text) if c in ("bottleneck", "reason") else html.escape(text)
            tds.append(f'<td class="{" ".join(classes)}"{title}>{cell}</td>')
        best = ' class="best"' if str(r.get("point")) == sw.answer_name() else ""
        body.append(f"<tr{best}>{''.join(tds)}</tr>")
    return (f'<div class="tablebox"><table id="results"><thead><tr>{head}</tr></thead>'
            f'<tbody>{"".join(body)}</tbody></table></div>')


def answer_box(sw):
    asked = []
    if sw.goals:
        asked.append("goals " + ", ".join(g.text for g in sw.goals))
    if sw.minimize:
        asked.append(f"least {sw.minimize}")
    question = html.escape("; ".join(asked))
    if sw.answer:
        name = str(sw.answer.get("point"))
        row = next((r for r in sw.rows if str(r.get("point")) == name), {})
        values = sw.answer.get("values") or {a: row.get(a) for a in sw.axes}
        figures = sw.answer.get("figures") or {}
        fmt = lambda k, v: column_format(k, [x.get(k) for x in sw.rows] + [v],  # noqa: E731
                                         k in sw.axes)(v)
        vals = ", ".join(f"{html.escape(str(k))}={html.escape(fmt(k, v))}"
                         for k, v in values.items())
        figs = ", ".join(f"{html.escape(str(k))} {html.escape(fmt(k, v))}"
                         for k, v in figures.items())
        link = point_links(sw, row) if row else html.escape(name)
        return (f'<div class="answer" id="answer"><b>Answer: {vals or html.escape(name)}</b>'
                f"<br>point {link}" + (f"; {figs}" if figs else "")
                + (f'<br><span class="small">question: {question}; among the ok points that '
                   f"meet every goal</span>" if question else "") + "</div>")
    if asked:
        reason = html.escape(str(sw.answer_reason or "no point qualifies"))
        return (f'<div class="answer none" id="answer"><b>No answer:</b> {reason}'
                + (f'<br><span class="small">question: {question}</span>' if question else "")
                + "</div>")
    return ('<div class="answer unasked" id="answer"><b>No question asked</b> (binofeat-explore '
            "without --goal / --minimize): the table and the pictures below.</div>")


def status_summary(sw):
    counts = {}
    for r in sw.rows:
        counts[str(r.get("status"))] = counts.get(str(r.get("status")), 0) + 1
    chips = " ".join(f'<span class="{STATUS_CLASS.get(s, "none")}">{html.escape(s)}: {n}</span>'
                     for s, n in sorted(counts.items(), key=lambda sn: (
                         [c for c, _ in LEGEND].index(STATUS_CLASS.get(sn[0], "none")), sn[0])))
    legend = " ".join(f'<span class="{c}">{html.escape(t)}</span>' for c, t in LEGEND)
    return (f'<p class="legend">{len(sw.rows)} points: {chips}</p>'
            f'<p class="legend small">colours: {legend}; <span class="loss">a loss</span> '
            f'<span class="miss" style="color:#b00000;font-weight:bold">a missed goal</span> '
            f"&#9733; the answer</p>")



def plot_figures(sw):
    figs = list(FIGURES) + [f for f in ACCURACY if f[0] in sw.columns]
    extra = [g.figure for g in sw.goals if g.figure] + ([sw.minimize] if sw.minimize else [])
    for k in extra:
        if k not in [f[0] for f in figs] and any(_ok(r.get(k)) for r in sw.rows):
            figs.append((k, k))
    return figs


def is_latency(key):
    """A latency in PL cycles (latency_p99_cycles, latency_cycles.p99): drawn in ms."""
    return key.startswith("latency") and (key.endswith("_cycles") or "_cycles." in key)


def plot_value(sw, row, key):
    """The value drawn: latencies in ms with the point's own PL clock."""
    v = _num(row.get(key))
    if is_latency(key):
        mhz = sw.mhz.get(row.get("point"))
        return v / (mhz * 1e3) if mhz else math.nan
    return v


def goal_line(sw, g):
    """A goal's target in the units drawn, or None (latency goals need one PL clock)."""
    if not is_latency(g.figure):
        return g.value
    clocks = {m for m in sw.mhz.values() if m}
    return g.value / (clocks.pop() * 1e3) if len(clocks) == 1 else None


def mark(ax, x, y, cls, colour, shape):
    """A point as its status says: ok filled, degraded hollow, the rest a cross (red: does not
    work, grey: no verdict); a point without a value is crossed at the bottom of the panel."""
    if math.isnan(y):
        if cls == "ok" or math.isnan(x):
            return
        ax.plot(x, 0.03, "X", color=CLASS_COLOUR[cls], markersize=9,
                transform=ax.get_xaxis_transform(), clip_on=False, zorder=5)
        return
    if cls == "ok":
        ax.plot(x, y, shape, color=colour, markersize=7, zorder=4)
    elif cls == "warn":
        ax.plot(x, y, shape, markerfacecolor="white", markeredgecolor=colour, markeredgewidth=2,
                markersize=8, zorder=4)
    else:
        ax.plot(x, y, "X", color=CLASS_COLOUR[cls], markersize=9, zorder=4)


def axis_positions(sw, axis):
    """x of each value of an axis: numbers as they are (log base 2 when they span 8x or more),
    other values in order of appearance."""
    vals = []
    for r in sw.rows:
        if r.get(axis) not in vals:
            vals.append(r.get(axis))
    if all(_ok(v) for v in vals):
        nums = sorted({_num(v) for v in vals})
        log = nums[0] > 0 and nums[-1] / nums[0] >= 8
        return (lambda v: _num(v)), nums, [column_format(axis, nums, True)(x) for x in nums], log
    return (lambda v: float(vals.index(v))), list(range(len(vals))), [str(v) for v in vals], False


def plot_axis(sw, axis, out):
    others = [a for a in sw.axes if a != axis]
    figures = plot_figures(sw)
    xpos, ticks, ticklabels, logx = axis_positions(sw, axis)
    ncols = min(3, len(figures))
    nrows = math.ceil(len(figures) / ncols)
    groups = {}
    for r in sw.rows:
        groups.setdefault(tuple(str(r.get(o)) for o in others), []).append(r)
    order = sorted(groups, key=lambda g: [(0, _num(v), "") if _ok(v) else (1, 0, v) for v in g])
    bottlenecks = sorted({str(r.get("bottleneck")) for r in sw.rows
                          if r.get("bottleneck") not in (None, "")})
    classes = [c for c, _ in LEGEND if any(status_class(r) == c for r in sw.rows)]
    answer = sw.answer_name()
    lines = []
    for i, g in enumerate(order):
        name = ", ".join(f"{o}={column_format(o, [r.get(o) for r in sw.rows], True)(v)}"
                         for o, v in zip(others, g)) or "all points"
        lines.append(plt.Line2D([], [], color=LINE_COLOURS[i % len(LINE_COLOURS)], lw=2,
                                label=name))
    shapes = [plt.Line2D([], [], marker=MARKERS[i % len(MARKERS)], ls="", color="#444",
                         label=b) for i, b in enumerate(bottlenecks)]
    status_handle = {
        "ok": dict(marker="o", color="#444", label="ok (filled)"),
        "warn": dict(marker="o", markerfacecolor="white", markeredgecolor="#444",
                     markeredgewidth=2, label="degraded (hollow)"),
        "bad": dict(marker="X", color=CLASS_COLOUR["bad"],
                    label="failed / unsustainable / stalled"),
        "none": dict(marker="X", color=CLASS_COLOUR["none"], label="interrupted / other")}
    marks = [plt.Line2D([], [], ls="", markersize=8, **status_handle[c]) for c in classes]
    if answer:
        marks.append(plt.Line2D([], [], marker="o", ls="", markersize=13, markerfacecolor="none",
                                markeredgecolor="#f2b600", markeredgewidth=2.5, label="answer"))
    if sw.goals:
        marks.append(plt.Line2D([], [], color="#c62828", ls="--", lw=1.3, label="goal"))
    if not others:
        lines = []  # one line: nothing to tell apart
    line_cols = max(1, math.ceil(len(lines) / 6))
    shape_cols = 1 if len(shapes) <= 3 else 2
    mark_cols = 1 if len(marks) <= 3 else 2
    legend_rows = max(math.ceil(len(lines) / line_cols), math.ceil(len(shapes) / shape_cols),
                      math.ceil(len(marks) / mark_cols))
    legend_h = 0.17 * legend_rows + 0.3
    panel_h = 3.1
    fig_h = nrows * panel_h + legend_h
    fig, panels = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, fig_h), squeeze=False)
    for ax in panels.flat[len(figures):]:
        ax.set_visible(False)
    for ax, (key, label) in zip(panels.flat, figures):
        for i, g in enumerate(order):
            colour = LINE_COLOURS[i % len(LINE_COLOURS)]
            members = sorted(groups[g], key=lambda r: xpos(r.get(axis)))
            pts = [(xpos(r.get(axis)), plot_value(sw, r, key), r) for r in members]
            drawn = [(x, y) for x, y, _ in pts if not math.isnan(y)]
            ax.plot([p[0] for p in drawn], [p[1] for p in drawn], "-", color=colour, lw=1.2)
            for x, y, r in pts:
                b = str(r.get("bottleneck"))
                shape = MARKERS[bottlenecks.index(b) % len(MARKERS)] if b in bottlenecks else "o"
                mark(ax, x, y, status_class(r), colour, shape)
                if answer and str(r.get("point")) == answer and not math.isnan(y):
                    ax.plot(x, y, "o", markersize=15, markerfacecolor="none",
                            markeredgecolor="#f2b600", markeredgewidth=2.5, zorder=6)
        for g in sw.goals:
            if g.figure == key:
                t = goal_line(sw, g)
                if t is not None:
                    ax.axhline(t, color="#c62828", ls="--", lw=1.3, zorder=3)
                    ax.annotate(f"goal {g.text}", (1, t), xycoords=("axes fraction", "data"),
                                xytext=(-3, 3), textcoords="offset points", ha="right",
                                fontsize=7.5, color="#c62828", zorder=7,
                                bbox=dict(fc="white", ec="none", alpha=0.75, pad=0.5))
        if logx:
            ax.set_xscale("log", base=2)
        ax.set_xticks(ticks)
        ax.set_xticklabels(ticklabels, fontsize=8)
        ax.minorticks_off()
        ax.set_xlabel(axis, fontsize=9)
        ylabel = f"{label} [ms]" if is_latency(key) else label
        ax.set_ylabel(ylabel, fontsize=9)
        ax.set_title(ylabel, fontsize=10)
        ax.tick_params(axis="y", labelsize=8)
        ax.grid(alpha=0.3)
    for x, hs, title, nc in ((0.01, lines, "line: " + ", ".join(others), line_cols),
                             (0.38, shapes, "marker shape: bottleneck", shape_cols),
                             (0.62, marks, "marker: status", mark_cols)):
        if hs:
            fig.legend(handles=hs, loc="upper left", bbox_to_anchor=(x, 1), ncol=nc, fontsize=8,
                       title=title, title_fontsize=8, frameon=False, alignment="left",
                       borderaxespad=0.2, labelspacing=0.3)
    fig.tight_layout(rect=(0, 0, 1, 1 - legend_h / fig_h))
    save(fig, out)


def pareto(points):
    """The points no other point beats in both cost (lower) and the figure (higher)."""
    front = []
    for c, f, r in sorted(points, key=lambda p: (p[0], -p[1])):
        if not front or f > front[-1][1]:
            front.append((c, f, r))
    return front


def plot_pareto(sw, out, figure="fps"):
    rows = sw.rows
    costs = [(k, lb) for k, lb in COSTS if any(_ok(r.get(k)) for r in rows)]
    if not costs:
        raise ReportError("no point reports resources")
    ncols = min(4, len(costs))
    fig, panels = plt.subplots(1, ncols, figsize=(3.45 * ncols, 3.9), squeeze=False)
    answer = sw.answer_name()
    seen = set()
    for ax, (key, label) in zip(panels[0], costs):
        pts = [(_num(r.get(key)), _num(r.get(figure)), r) for r in rows
               if _ok(r.get(key)) and _ok(r.get(figure))]
        good = [p for p in pts if status_class(p[2]) == "ok"]
        ax.plot([p[0] for p in good], [p[1] for p in good], "o", color="#999")
        for c, f, r in pts:
            seen.add(status_class(r))
            if status_class(r) != "ok":
                mark(ax, c, f, status_class(r), "#999", "o")
            if answer and str(r.get("point")) == answer:
                ax.plot(c, f, "o", markersize=14, markerfacecolor="none",
                        markeredgecolor="#f2b600", markeredgewidth=2.5, zorder=6)
        front = pareto(good)
        ax.plot([p[0] for p in front], [p[1] for p in front], "-o", color="#1f5fbf")
        for c, f, r in front:
            ax.annotate(str(r.get("point", ""))[5:40], (c, f), fontsize=6,
                        xytext=(3, -8), textcoords="offset points")
        for g in sw.goals:
            if g.figure == figure:
                ax.axhline(g.value, color="#c62828", ls="--", lw=1.2)
            elif g.figure == key:
                ax.axvline(g.value, color="#c62828", ls="--", lw=1.2)
        ax.set_xlabel(label, fontsize=9)
        ax.set_ylabel(figure, fontsize=9)
        ax.tick_params(labelsize=8)
        ax.grid(alpha=0.3)
    handles = [plt.Line2D([], [], marker="o", ls="", color="#999", label="ok point"),
               plt.Line2D([], [], marker="o", color="#1f5fbf",
                          label="Pareto front of the ok points")]
    if "warn" in seen:
        handles.append(plt.Line2D([], [], marker="o", ls="", markerfacecolor="white",
                                  markeredgecolor="#999", markeredgewidth=2,
                                  label="degraded (left out)"))
    for c in ("bad", "none"):
        if c in seen:
            handles.append(plt.Line2D([], [], marker="X", ls="", color=CLASS_COLOUR[c],
                                      label=f"{'failed' if c == 'bad' else 'no verdict'} "
                                            "(left out)"))
    if answer:
        handles.append(plt.Line2D([], [], marker="o", ls="", markersize=12, markerfacecolor="none",
                                  markeredgecolor="#f2b600", markeredgewidth=2.5, label="answer"))
    if any(g.figure in [figure] + [k for k, _ in costs] for g in sw.goals):
        handles.append(plt.Line2D([], [], color="#c62828", ls="--", label="goal"))
    fig.legend(handles=handles, loc="upper center", ncol=len(handles), fontsize=8,
               frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.91))
    save(fig, out)



def make_reports(sw, page):
    """tools/report.py run on every point that has a stats.json; a point whose report fails
    is a note. Returns the number of reports made."""
    from .sim import cmd_run
    made = 0
    for r in sw.rows:
        pdir = sw.point_dir(r)
        if not os.path.isfile(os.path.join(pdir, "stats.json")):
            continue
        try:
            cmd_run(pdir)
            made += 1
        except Exception as e:  # noqa: BLE001 - one point's bad stats.json is not the sweep's
            page.note(f"run report of {r.get('point')} not made: {type(e).__name__}: {e}")
    return made


def cmd_sweep(d, reports=False):
    sw = Sweep(d)
    page = Page(f"Sweep: {', '.join(sw.axes) or 'one point'} ({len(sw.rows)} points)", CSS)
    page.reports = make_reports(sw, page) if reports else 0
    page.html(answer_box(sw))
    page.html(status_summary(sw))
    hidden = [r.get("point") for r in sw.rows if r.get("status") == "ok"
              and any(_ok(r.get(c)) and _num(r.get(c)) != 0 for c in loss_columns(sw))]
    if hidden:
        page.note(f"{len(hidden)} point(s) have status ok but lost data (see the drops columns): "
                  "made by a binofeat-sim that did not yet call such runs degraded.")
    for g in sw.goals:
        if g.figure is None:
            page.note(f"goal '{g.text}' not understood: not drawn")
        elif g.figure not in sw.columns:
            page.note(f"goal '{g.text}': no column {g.figure} in the table: not drawn")
        elif is_latency(g.figure) and goal_line(sw, g) is None:
            page.note(f"goal '{g.text}': the points run at different PL clocks, so its line "
                      "is not drawn in ms")
    if any(m is None for m in sw.mhz.values()):
        page.note("the PL clock of some points is unknown (no soc.pl_clock_mhz in their row, "
                  "config.cfg or stats.json): their latencies are not drawn")
    page.h2("Results")
    page.html(results_table(sw))
    page.html('<p class="small">Latencies in PL cycles (the pictures draw them in ms with each '
              "point's PL clock). A point's name opens its folder (points/&lt;name&gt;/: "
              "stats.json, CSVs, pcap, stderr); [report] its run report, made for every point by "
              "<code>tools/report.py sweep DIR --reports</code> or for one by "
              "<code>tools/report.py run DIR/points/&lt;name&gt;</code>.</p>")
    for axis in sw.axes:
        page.h2(f"Figures against {axis}")
        out = os.path.join(d, f"axis_{axis}.png")
        attempt(page, os.path.basename(out), lambda a=axis, o=out: (
            plot_axis(sw, a, o), page.picture(o, f"Every figure against {a}: one line per value "
                                              "of the other axes (legend), the marker's shape the "
                                              "bottleneck block, hollow a degraded point, a cross "
                                              "a point that did not finish ok (at the bottom when "
                                              "it has no value), dashed red a goal, the gold ring "
                                              "the answer.")))
    page.h2("Pareto fronts")
    out = os.path.join(d, "pareto.png")
    if any(_ok(r.get(k)) for r in sw.rows for k, _ in COSTS):
        attempt(page, "pareto.png", lambda: (plot_pareto(sw, out), page.picture(
            out, "fps against each resource; the line joins the ok points no other ok point "
                 "beats in both; degraded (hollow) and failed (cross) points are left out.")))
        for key, label in ACCURACY:
            if key in sw.columns:
                o = os.path.join(d, f"pareto_{key}.png")
                attempt(page, os.path.basename(o), lambda k=key, lb=label, o=o: (
                    plot_pareto(sw, o, k), page.picture(o, f"{lb} against each resource.")))
    else:
        page.note("No point reports FPGA resources (stats.json 'resources'): no Pareto fronts.")
    page.write(os.path.join(d, "index.html"))  # whole or not at all (common.write_whole)
    return page
