#!/usr/bin/python3
"""Pictures and an HTML page from a binofeat-sim run or a binofeat-eval directory.

    /usr/bin/python3 tools/report.py run DIR    # stats.json [+ trace.vcd] -> PNGs + DIR/report.html
    /usr/bin/python3 tools/report.py eval DIR   # binofeat-eval CSVs       -> PNGs + DIR/report.html

Only the Python standard library, numpy, matplotlib (Agg) and cv2 are used, so Debian's
python3-numpy, python3-matplotlib and python3-opencv are enough. File formats and the meaning of
every picture: docs/report.md.
"""
import csv
import glob
import html
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

DPI = 110
STAGES = ["capture_L", "capture_R", "rectify_L", "rectify_R", "extract_L", "extract_R",
          "match", "dma", "arm", "ethernet"]
METHOD_STYLE = {  # colour, line style, width: the two datapaths of the model stand out.
    "fixed": ("#1f5fbf", "-", 2.4), "float": ("#e07b00", "--", 2.0),
    "ORB": ("#2ca02c", "-", 1.3), "SIFT": ("#9467bd", "-", 1.3),
    "AKAZE": ("#8c564b", "-", 1.3), "BRISK": ("#e377c2", "-", 1.3)}
EXTRA_COLOURS = ["#17becf", "#bcbd22", "#7f7f7f", "#d62728", "#393b79", "#637939"]


class ReportError(Exception):
    """A fatal input problem: reported as one line on stderr, exit status 1."""


# ---------------------------------------------------------------------------------------------
# VCD reader (IEEE 1364 four-state subset as written by SystemC: scalars, vectors, reals).

class Vcd:
    """Header (timescale, scoped signal names) and, on demand, the changes of chosen signals."""

    def __init__(self, path):
        self.path = path
        self.timescale_s = 1e-12
        self.signals = {}  # "soc.rect.line_buffer_rows" -> (id code, width)
        self._body_offset = 0
        self._read_header()

    def _read_header(self):
        scopes, tokens = [], []
        with open(self.path, "r", errors="replace") as f:
            while True:
                line = f.readline()
                if not line:
                    raise ReportError(f"{self.path}: no $enddefinitions")
                tokens.extend(line.split())
                if "$enddefinitions" in tokens:
                    self._body_offset = f.tell()
                    break
        i = 0
        while i < len(tokens):
            t = tokens[i]
            j = tokens.index("$end", i) if "$end" in tokens[i:] else len(tokens)
            args = tokens[i + 1:j]
            if t == "$timescale":
                self.timescale_s = _parse_timescale("".join(args))
            elif t == "$scope" and len(args) >= 2:
                scopes.append(args[1])
            elif t == "$upscope" and scopes:
                scopes.pop()
            elif t == "$var" and len(args) >= 4:
                width, code, name = int(args[1]), args[2], args[3]
                self.signals[".".join(scopes + [name])] = (code, width)
            i = j + 1 if t.startswith("$") else i + 1

    def changes(self, names):
        """{name: (times in seconds, values)}; the last value wins within one time stamp."""
        wanted = {}
        for n in names:
            wanted.setdefault(self.signals[n][0], []).append(n)
        data = {code: ([], []) for code in wanted}
        now, in_comment = 0, False
        with open(self.path, "r", errors="replace") as f:
            f.seek(self._body_offset)
            for line in f:
                toks = line.split()
                k = 0
                while k < len(toks):
                    t = toks[k]
                    k += 1
                    if in_comment:
                        in_comment = t != "$end"
                        continue
                    c = t[0]
                    if c == "#":
                        now = int(t[1:])
                        continue
                    if c == "$":
                        in_comment = t == "$comment"
                        continue
                    if c in "bBrR":
                        if k >= len(toks):
                            break
                        code = toks[k]
                        k += 1
                        raw = t[1:]
                    else:
                        code, raw = t[1:], c
                    if code not in data:
                        continue
                    value = _vcd_value(c, raw)
                    ts, vs = data[code]
                    if ts and ts[-1] == now:
                        vs[-1] = value
                    else:
                        ts.append(now)
                        vs.append(value)
        out = {}
        for code, (ts, vs) in data.items():
            arr_t = np.asarray(ts, dtype=float) * self.timescale_s
            for n in wanted[code]:
                out[n] = (arr_t, np.asarray(vs, dtype=float))
        return out


def _parse_timescale(text):
    m = re.fullmatch(r"(\d+)\s*(s|ms|us|ns|ps|fs)", text.strip())
    if not m:
        raise ReportError(f"unreadable VCD timescale '{text}'")
    unit = {"s": 1, "ms": 1e-3, "us": 1e-6, "ns": 1e-9, "ps": 1e-12, "fs": 1e-15}[m.group(2)]
    return int(m.group(1)) * unit


def _vcd_value(kind, raw):
    if kind in "rR":
        return float(raw)
    if kind in "bB":
        return float(int(raw, 2)) if set(raw) <= {"0", "1"} else math.nan
    return float(raw) if raw in "01" else math.nan


# ---------------------------------------------------------------------------------------------
# Shared helpers: HTML page, tables, file reading.

CSS = """body{font-family:sans-serif;max-width:1200px;margin:1em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #bbb;padding:2px 8px;
text-align:left}th{background:#eee}td.num{text-align:right;font-family:monospace}
img{max-width:100%;border:1px solid #ddd}figure{margin:1em 0}figcaption{color:#555}
.note{background:#fff4d6;border-left:4px solid #e0a800;padding:4px 8px}"""


class Page:
    def __init__(self, title):
        self.title, self.parts, self.notes, self.pictures = title, [], [], []

    def h2(self, text):
        self.parts.append(f"<h2>{html.escape(text)}</h2>")

    def text(self, text):
        self.parts.append(f"<p>{html.escape(text)}</p>")

    def note(self, text):
        self.notes.append(text)
        self.parts.append(f'<p class="note">{html.escape(text)}</p>')

    def picture(self, path, caption):
        name = os.path.basename(path)
        self.pictures.append(path)
        self.parts.append(f'<figure><a href="{html.escape(name)}"><img src="{html.escape(name)}" '
                          f'alt="{html.escape(name)}"></a><figcaption>{html.escape(caption)}'
                          f"</figcaption></figure>")

    def table(self, header, rows, details=None):
        cells = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
        body = []
        for r in rows:
            tds = []
            for v in r:
                num = isinstance(v, (int, float)) or _looks_numeric(v)
                tds.append(f'<td{" class=num" if num else ""}>{html.escape(_fmt(v))}</td>')
            body.append("<tr>" + "".join(tds) + "</tr>")
        t = f"<table><tr>{cells}</tr>{''.join(body)}</table>"
        if details:
            t = f"<details><summary>{html.escape(details)}</summary>{t}</details>"
        self.parts.append(t)

    def write(self, path):
        doc = (f"<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>"
               f"{html.escape(self.title)}</title><style>{CSS}</style></head><body>"
               f"<h1>{html.escape(self.title)}</h1>{''.join(self.parts)}</body></html>\n")
        with open(path, "w") as f:
            f.write(doc)


def _looks_numeric(v):
    return isinstance(v, str) and re.fullmatch(r"-?[\d.,]+(e[-+]?\d+)?( ?[%a-zA-Z/]+)?", v) is not None


def _fmt(v):
    if isinstance(v, bool) or v is None:
        return str(v)
    if isinstance(v, float):
        if v != v:
            return "n/a"
        if v == int(v) and abs(v) < 1e15:
            return f"{int(v):,}"
        return f"{v:.4g}" if abs(v) < 1e5 else f"{v:,.0f}"
    if isinstance(v, int):
        return f"{v:,}"
    return str(v)


def read_csv(path, required):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError("no data rows")
    missing = [c for c in required if c not in rows[0]]
    if missing:
        raise ValueError(f"missing column(s) {', '.join(missing)}")
    return rows


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def truthy(v):
    return str(v).strip().lower() in ("1", "true", "yes", "y", "on", "t")


def method_style(method, order):
    if method in METHOD_STYLE:
        return METHOD_STYLE[method]
    return (EXTRA_COLOURS[order.index(method) % len(EXTRA_COLOURS)], ":", 1.3)


def methods_in(rows):
    seen = []
    for r in rows:
        if r["method"] not in seen:
            seen.append(r["method"])
    known = [m for m in METHOD_STYLE if m in seen]
    return known + [m for m in seen if m not in known]


def save(fig, path):
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def attempt(page, what, fn, *args):
    """Run one picture; an unreadable optional input becomes a note instead of a failure."""
    try:
        fn(*args)
    except ReportError:
        raise
    except Exception as e:  # noqa: BLE001 - any bad optional input is reported, not fatal
        page.note(f"{what} skipped: {type(e).__name__}: {e}")


# ---------------------------------------------------------------------------------------------
# run DIR: a binofeat-sim output directory.

class Run:
    def __init__(self, d, stats):
        self.dir, self.s = d, stats
        cfg = stats.get("config", {})
        self.mhz = float(cfg.get("soc.pl_clock_mhz", 100) or 100)
        self.mode = cfg.get("soc.mode", "binocular")

    def ms(self, cycles):
        return np.asarray(cycles, dtype=float) / (self.mhz * 1e3)


def frame_label(stage, frame, mode):
    if stage.endswith("_L"):
        return f"{frame}L"
    if stage.endswith("_R"):
        return f"{frame}R"
    if stage == "match":
        if mode == "monocular":
            return f"{frame}T"
        return f"{frame}S" if frame == 0 else f"{frame}T/S"
    return str(frame)


def plot_timeline(run, out):
    frames = run.s.get("frames", [])
    rows = [s for s in STAGES if any(s in f.get("stages", {}) for f in frames)]
    if not rows:
        raise ValueError("stats.json has no per-frame stage times")
    bars = []  # (row, frame, start, end) in cycles
    for f in frames:
        for st, se in f.get("stages", {}).items():
            if st in rows and se.get("end", 0) > se.get("start", 0):
                bars.append((rows.index(st), f["frame"], se["start"], se["end"], st))
    t_end = max(run.s.get("simulated_cycles", 0), max(b[3] for b in bars))
    done = [f for f in frames if f.get("done_cycle", 0) > 0]
    zoom = None
    if len(done) >= 4:  # three extraction periods of the steady state, as the paper draws it
        j = done[1] if len(done) >= 5 else done[0]
        k = next(f for f in done if f["frame"] == j["frame"] + 2) if any(
            f["frame"] == j["frame"] + 2 for f in done) else done[-1]
        x0 = j["stages"]["extract_L"]["start"]
        x1 = max(k["stages"]["extract_R" if "extract_R" in k["stages"] else "extract_L"]["end"],
                 k["done_cycle"])
        zoom = (x0, x1, j["frame"], k["frame"])
    panels = [(0, t_end, "whole run")] + ([(zoom[0], zoom[1], "zoom")] if zoom else [])
    fig, axes = plt.subplots(len(panels), 1, figsize=(14, 3.0 + 3.2 * len(panels)), squeeze=False)
    cmap = plt.get_cmap("tab10")
    for ax, (x0, x1, kind) in zip(axes[:, 0], panels):
        x0ms, x1ms = float(run.ms(x0)), float(run.ms(x1))
        span = x1ms - x0ms
        ax.set_xlim(x0ms - 0.01 * span, x1ms + 0.01 * span)
        fig.canvas.draw()
        pts_per_ms = ax.get_window_extent().width / span  # display points per ms (dpi 72 pt)
        pts_per_ms *= 72.0 / fig.dpi
        for row, frame, s, e, st in bars:
            sm, em = float(run.ms(s)), float(run.ms(e))
            if em < x0ms or sm > x1ms:
                continue
            w = max(em - sm, 0.004 * span)
            ax.barh(row, w, left=sm, height=0.7, color=cmap(frame % 10), edgecolor="black",
                    linewidth=0.5)
            label = frame_label(st, frame, run.mode)
            fs = 8 if kind == "zoom" else 7
            need = (0.62 * fs * len(label) + 2) / pts_per_ms  # label width in ms
            vs, ve = max(sm, x0ms), min(sm + w, x1ms)
            if ve - vs >= need:
                ax.text((vs + ve) / 2, row, label, ha="center", va="center", fontsize=fs)
            elif kind == "zoom" and ve + need < x1ms:
                ax.text(ve + 0.003 * span, row, label, ha="left", va="center", fontsize=fs)
            elif kind == "zoom" and vs - need > x0ms:
                ax.text(vs - 0.003 * span, row, label, ha="right", va="center", fontsize=fs)
        ax.set_yticks(range(len(rows)))
        ax.set_yticklabels(rows)
        ax.set_ylim(len(rows) - 0.4, -0.6)
        ax.grid(axis="x", alpha=0.3)
        ax.set_xlabel(f"simulated time [ms]  (PL clock {run.mhz:g} MHz)")
        if kind == "zoom":
            ax.set_title(f"Zoom on the extraction of frames {zoom[2]}..{zoom[3]}: extraction of "
                         f"frame k (kL, kR) overlaps matching of frame k-1 "
                         f"(T = trace, S = stereo)")
        else:
            ax.set_title("Schedule of extraction and matching per stage (paper Figure 4), "
                         "one bar per frame, coloured by frame number")
    fig.tight_layout()
    save(fig, out)


OCC_LEAF = re.compile(r"(^|_)(records|rows|level|queue|lines|occupancy|fill|entries|count|used)$")
NOT_OCC = re.compile(r"state|bank|busy|frame|stall|irq|port|^line$")


def buffer_signals(vcd, buffers):
    """VCD signals that are buffer fill levels, each with its stats.json buffer name (or None)."""
    found = {}
    for full in vcd.signals:
        name = full[4:] if full.startswith("soc.") else full
        leaf = name.rsplit(".", 1)[-1]
        match = [b for b in buffers if name == b or name.startswith(b + "_") or
                 name.startswith(b + ".")]
        owner = max(match, key=len) if match else None
        if NOT_OCC.search(leaf) or vcd.signals[full][1] < 2:
            continue
        if OCC_LEAF.search(leaf) or owner:
            found[full] = (name, owner)
    return found


PIPELINE = ["camera", "capture", "frame_buffers", "rect", "fe", "mb", "me", "tx_fifo", "dma",
            "arm", "eth"]


def _pipeline_rank(name):
    block = name.split(".", 1)[0]
    base = re.sub(r"_[LR]$", "", block)
    return (PIPELINE.index(base) if base in PIPELINE else len(PIPELINE), name)


def plot_buffers_vcd(run, vcd, out, page):
    buffers = run.s.get("buffers", {})
    sigs = buffer_signals(vcd, buffers)
    if not sigs:
        raise ValueError("no buffer fill-level signals in trace.vcd")
    data = vcd.changes(list(sigs))
    groups = {}
    for full, (name, owner) in sorted(sigs.items(), key=lambda kv: _pipeline_rank(kv[1][0])):
        key = re.sub(r"\d+(?=\.|_|$)", "", owner or name)  # mb.section0..4 share one panel
        groups.setdefault(key, []).append((full, name, owner))
    t_end = max((float(t[-1]) for t, _ in data.values() if len(t)), default=0.0) * 1e3
    t_end = max(t_end, float(run.ms(run.s.get("simulated_cycles", 0))))
    fig, axes = plt.subplots(len(groups), 1, figsize=(14, 1.0 + 1.9 * len(groups)), sharex=True,
                             squeeze=False)
    unknown = []
    for ax, (key, members) in zip(axes[:, 0], groups.items()):
        peak_pct, raw = 0.0, False
        for full, name, owner in members:
            t, v = data[full]
            if len(t) == 0:
                continue
            t = np.append(t * 1e3, t_end)
            v = np.append(v, v[-1])
            cap = buffers.get(owner, {}).get("capacity") if owner else None
            if cap:
                y = 100.0 * v / cap
                label = f"{name} (capacity {cap:g}, max {np.nanmax(v):g})"
            else:
                y, raw = v, True
                unknown.append(name)
                label = f"{name} (capacity unknown, max {np.nanmax(v):g})"
            peak_pct = max(peak_pct, float(np.nanmax(y)))
            line, = ax.plot(t, y, drawstyle="steps-post", linewidth=1.0, label=label)
            if len(members) == 1:
                ax.fill_between(t, y, step="post", alpha=0.25, color=line.get_color())
        ax.set_ylabel("entries" if raw else "% of capacity")
        top = peak_pct * 1.15 if raw or peak_pct < 60 else 105
        ax.set_ylim(0, max(top, 1.0))
        if not raw and top >= 100:
            ax.axhline(100, color="red", linestyle=":", linewidth=1)
        ax.set_title(key, fontsize=10, loc="left")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right", ncol=min(len(members), 3), framealpha=0.8)
    axes[-1, 0].set_xlabel("simulated time [ms]")
    axes[-1, 0].set_xlim(0, t_end)
    fig.suptitle("Buffer occupancy over time (trace.vcd), normalised to capacity from stats.json")
    fig.tight_layout()
    save(fig, out)
    if unknown:
        page.note("no capacity in stats.json for " + ", ".join(sorted(set(unknown))) +
                  ": plotted in raw entries")


def plot_buffers_stats(run, out):
    buffers = run.s.get("buffers", {})
    if not buffers:
        raise ValueError("stats.json has no buffers")
    names = sorted(buffers)
    caps = [buffers[n].get("capacity") or math.nan for n in names]
    mx = [100 * buffers[n].get("max", 0) / c for n, c in zip(names, caps)]
    mean = [100 * buffers[n].get("mean", 0) / c for n, c in zip(names, caps)]
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(12, 5))
    ax.bar(x - 0.2, mx, 0.4, label="max", color="#1f5fbf")
    ax.bar(x + 0.2, mean, 0.4, label="mean (time-weighted)", color="#9ecae1")
    for i, n in enumerate(names):
        ax.text(i - 0.2, mx[i], f"{buffers[n].get('max', 0):g}", ha="center", va="bottom",
                fontsize=7)
    ax.set_xticks(x)
    ax.set_xticklabels([f"{n}\n(cap {c:g})" for n, c in zip(names, caps)], fontsize=8)
    ax.set_ylabel("% of capacity")
    ax.set_ylim(0, 110)
    ax.axhline(100, color="red", linestyle=":", linewidth=1)
    ax.set_title("Buffer occupancy from stats.json (no trace.vcd): max and mean, "
                 "numbers = max entries")
    ax.legend()
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    save(fig, out)


def plot_ddr(run, out):
    tl = run.s["ddr_timeline"]
    bin_c, b = float(tl["bin_cycles"]), np.asarray(tl["bytes"], dtype=float)
    if len(b) == 0:
        raise ValueError("ddr_timeline has no bins")
    starts = np.arange(len(b)) * bin_c
    widths = np.full(len(b), bin_c)
    sim = run.s.get("simulated_cycles", 0)
    if sim and starts[-1] < sim < starts[-1] + bin_c:  # the last bin is cut by the end of the run
        widths[-1] = sim - starts[-1]
    clk = run.mhz * 1e6
    gbs = b / (widths / clk) / 1e9
    cfg = run.s.get("config", {})
    bpc = cfg.get("ddr.bytes_per_cycle")
    fig, ax = plt.subplots(figsize=(14, 4.5))
    t = run.ms(np.append(starts, starts[-1] + widths[-1]))
    ax.stairs(gbs, t, fill=True, alpha=0.35, color="#1f5fbf")
    ax.stairs(gbs, t, color="#1f5fbf", linewidth=0.8, label=f"DDR traffic (bins of {bin_c:g} "
              f"cycles = {float(run.ms(bin_c)) * 1e3:g} us)")
    mean = b.sum() / (widths.sum() / clk) / 1e9
    ax.axhline(mean, color="#1f5fbf", linestyle="--", linewidth=1, label=f"mean {mean:.3f} GB/s")
    top = float(np.max(gbs))
    if bpc:
        peak = float(bpc) * clk / 1e9
        ax.axhline(peak, color="red", linewidth=1.5,
                   label=f"configured peak {peak:.2f} GB/s ({bpc:g} B/cycle x {run.mhz:g} MHz)")
        top = max(top, peak)
    ax.set_ylim(0, top * 1.15)
    ax.set_xlim(0, float(t[-1]))
    ax.set_xlabel("simulated time [ms]")
    ax.set_ylabel("DDR bandwidth [GB/s]")
    ddr = run.s.get("ddr", {})
    ax.set_title(f"DDR bandwidth (read + write) - {ddr.get('bytes_read', 0) / 1e6:.2f} MB read, "
                 f"{ddr.get('bytes_written', 0) / 1e6:.2f} MB written, "
                 f"utilisation {100 * ddr.get('utilisation', 0):.1f} %")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, out)


def latency_parts(f):
    """Latency of one frame split into phases (cycles), or None when stage times are missing."""
    st = f.get("stages", {})
    try:
        cap_end = max(st[s]["end"] for s in ("capture_L", "capture_R") if s in st)
        ext_end = max(st[s]["end"] for s in ("extract_L", "extract_R") if s in st)
        marks = [f["first_pixel_cycle"], cap_end, st["rectify_L"]["start"], ext_end,
                 st["match"]["end"], f["done_cycle"]]
    except (KeyError, ValueError):
        return None
    return [max(0, b - a) for a, b in zip(marks, marks[1:])]


def plot_latency(run, out):
    frames = [f for f in run.s.get("frames", []) if f.get("done_cycle", 0) > 0]
    if not frames:
        raise ValueError("no completed frames")
    idx = np.array([f["frame"] for f in frames])
    lat = run.ms([f["latency_cycles"] for f in frames])
    fig, ax = plt.subplots(figsize=(12, 5))
    parts = [latency_parts(f) for f in frames]
    names = ["capture (DVP -> DDR)", "waiting in DDR ping-pong", "rectify + extract",
             "match", "DMA + ARM + Ethernet"]
    colours = ["#9ecae1", "#d9d9d9", "#1f5fbf", "#e07b00", "#2ca02c"]
    if all(p is not None for p in parts):
        bottom = np.zeros(len(frames))
        for k in range(len(names)):
            h = run.ms([p[k] for p in parts])
            ax.bar(idx, h, 0.7, bottom=bottom, color=colours[k], label=names[k])
            bottom += h
    else:
        ax.bar(idx, lat, 0.7, color="#1f5fbf", label="latency")
    mean = float(run.ms(run.s.get("latency_cycles", {}).get("mean", np.mean(
        [f["latency_cycles"] for f in frames]))))
    ax.axhline(mean, color="black", linestyle="--", linewidth=1, label=f"mean {mean:.2f} ms")
    period = run.s.get("frame_period_cycles")
    if period:
        ax.axhline(float(run.ms(period)), color="red", linestyle=":", linewidth=1.2,
                   label=f"frame period {float(run.ms(period)):.3f} ms")
    if len(frames) <= 30:
        for i, v in zip(idx, lat):
            ax.text(i, v, f"{v:.2f}", ha="center", va="bottom", fontsize=7)
    ax.set_xlabel("frame (processed frame number)")
    ax.set_ylabel("latency [ms]")
    sec = ax.secondary_yaxis("right", functions=(lambda m: m * run.mhz / 1e3,
                                                 lambda c: c * 1e3 / run.mhz))
    sec.set_ylabel("latency [M cycles]")
    ax.set_xticks(idx if len(idx) <= 30 else ax.get_xticks())
    ax.set_ylim(0, float(max(lat.max(), mean)) * 1.3)
    ax.set_title("Per-frame latency: first pixel from the camera -> last result sent on Ethernet")
    ax.legend(loc="upper left", fontsize=8, ncol=2)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    save(fig, out)


def summary_rows(run):
    s, ms = run.s, run.ms
    lat = s.get("latency_cycles", {})
    ddr = s.get("ddr", {})
    sim = s.get("simulator", {})
    cyc = s.get("simulated_cycles", 0)
    rows = [("input", s.get("input", "n/a"), ""),
            ("mode / clock", f"{run.mode}, {run.mhz:g} MHz", ""),
            ("fps (steady state)", f"{s.get('fps', math.nan):.3f}", "frames/s")]
    period = s.get("frame_period_cycles", math.nan)
    rows.append(("frame period", f"{period:,.1f} cycles", f"{float(ms(period)):.4f} ms"))
    for k in ("min", "mean", "max"):
        v = lat.get(k, math.nan)
        rows.append((f"latency {k}", f"{v:,.0f} cycles", f"{float(ms(v)):.4f} ms"))
    rows += [("simulated time", f"{cyc:,} cycles", f"{float(ms(cyc)):.3f} ms"),
             ("frames processed", s.get("frames_processed", "n/a"), ""),
             ("frames dropped (cameras)", s.get("frames_dropped", "n/a"), ""),
             ("records dropped (multi buffer full)", s.get("records_dropped", "n/a"), ""),
             ("matches sent", s.get("matches", "n/a"), ""),
             ("DDR utilisation", f"{100 * ddr.get('utilisation', math.nan):.2f} %",
              f"{ddr.get('bytes_read', 0):,} B read, {ddr.get('bytes_written', 0):,} B written")]
    wall = sim.get("wall_seconds", math.nan)
    rows += [("simulator wall time", f"{wall:.3f} s",
              f"{float(ms(cyc)) / 1e3 / wall:.3g} x real time" if wall else ""),
             ("simulator speed", f"{sim.get('simulated_cycles_per_second', math.nan):.3g} cycles/s",
              f"{sim.get('frames_per_wall_second', math.nan):.3g} frames/s")]
    for k, v in sorted(s.get("counters", {}).items()):
        rows.append((f"counter {k}", v, ""))
    return rows


def cmd_run(d):
    stats_path = os.path.join(d, "stats.json")
    if not os.path.isfile(stats_path):
        raise ReportError(f"{stats_path}: not found (expected a binofeat-sim --out directory)")
    try:
        with open(stats_path) as f:
            stats = json.load(f)
    except (OSError, ValueError) as e:
        raise ReportError(f"{stats_path}: unreadable: {e}") from e
    if not isinstance(stats, dict):
        raise ReportError(f"{stats_path}: not a JSON object")
    run = Run(d, stats)
    page = Page(f"binofeat-sim run: {os.path.basename(os.path.abspath(d))}")
    page.h2("Summary")
    page.table(["quantity", "value", ""], summary_rows(run))
    stages = stats.get("stages", {})
    page.h2("Per-stage utilisation")
    page.table(["stage", "busy cycles", "utilisation"],
               [(k, v.get("busy_cycles", 0), f"{100 * v.get('utilisation', 0):.2f} %")
                for k, v in sorted(stages.items())])
    page.h2("Schedule (paper Figure 4)")
    p = os.path.join(d, "timeline.png")
    attempt(page, "timeline.png", lambda: (plot_timeline(run, p), page.picture(
        p, "One row per stage, one bar per frame from its start to its end cycle (kL / kR: left"
           " / right image of frame k; kT/S: trace and stereo matching of frame k; frame 0 has"
           " no trace match). The lower panel zooms into two frames of the steady state.")))
    page.h2("Buffer occupancy")
    p = os.path.join(d, "buffers.png")
    vcd_path = os.path.join(d, "trace.vcd")
    if os.path.isfile(vcd_path):
        def buffers_vcd():
            plot_buffers_vcd(run, Vcd(vcd_path), p, page)
            page.picture(p, "Fill level of every buffer signal in trace.vcd over time, in % of "
                            "the capacity stats.json gives (a VCD window covers only its "
                            "--vcd-start..--vcd-end).")
        attempt(page, "buffers.png from trace.vcd", buffers_vcd)
    else:
        page.note("trace.vcd not found (run binofeat-sim with --vcd): buffer occupancy shown "
                  "as max and mean from stats.json")
    if p not in page.pictures:
        attempt(page, "buffers.png from stats.json", lambda: (plot_buffers_stats(run, p),
                page.picture(p, "Max and time-weighted mean occupancy per buffer, % of capacity.")))
    page.table(["buffer", "capacity", "max", "mean"],
               [(k, v.get("capacity"), v.get("max"), v.get("mean"))
                for k, v in sorted(stats.get("buffers", {}).items())], details="buffer table")
    page.h2("DDR bandwidth")
    p = os.path.join(d, "ddr_bandwidth.png")
    if "ddr_timeline" in stats:
        attempt(page, "ddr_bandwidth.png", lambda: (plot_ddr(run, p), page.picture(
            p, "DDR bytes per bin (reads and writes of all AXI ports) as GB/s; red line: the "
               "configured peak ddr.bytes_per_cycle x PL clock.")))
    else:
        page.note("stats.json has no ddr_timeline: DDR bandwidth picture skipped")
    page.h2("Latency")
    p = os.path.join(d, "latency.png")
    attempt(page, "latency.png", lambda: (plot_latency(run, p), page.picture(
        p, "Latency of every completed frame, split at the stage boundaries of stats.json.")))
    page.h2("Configuration")
    page.table(["parameter", "value"], sorted(stats.get("config", {}).items()),
               details=f"{len(stats.get('config', {}))} parameters")
    others = [f for f in ("features.csv", "matches.csv", "ethernet.pcap", "trace.vcd")
              if os.path.isfile(os.path.join(d, f))]
    if others:
        page.parts.append("<p>Other outputs: " + ", ".join(
            f'<a href="{html.escape(f)}">{html.escape(f)}</a>' for f in others) + "</p>")
    page.write(os.path.join(d, "report.html"))
    return page


# ---------------------------------------------------------------------------------------------
# eval DIR: a binofeat-eval output directory.

def pct(values):
    """Fractions in [0, 1] as percent; values already above 1 are taken as percent."""
    a = np.asarray(values, dtype=float)
    return a if np.nanmax(a) > 1.0 else 100.0 * a


def plot_curve(path, cond, out):
    rows = read_csv(path, ["method", "threshold", "recall", "one_minus_precision"])
    methods = methods_in(rows)
    fig, ax = plt.subplots(figsize=(7.5, 6))
    xmax = ymax = 0.0
    for m in methods:
        pts = sorted((num(r["threshold"]), num(r["one_minus_precision"]), num(r["recall"]))
                     for r in rows if r["method"] == m)
        x, y = [p[1] for p in pts], [p[2] for p in pts]
        c, ls, lw = method_style(m, methods)
        ax.plot(x, y, ls, color=c, linewidth=lw, marker="o", markersize=3, label=m)
        xmax, ymax = max(xmax, np.nanmax(x)), max(ymax, np.nanmax(y))
    ax.set_xlim(0, min(1.0, max(0.05, xmax * 1.08)))
    ax.set_ylim(0, min(1.0, max(0.05, ymax * 1.1)))
    ax.set_xlabel("1 - precision  (false / (correct + false))")
    ax.set_ylabel("recall  (correct / correspondences)")
    ax.set_title(f"Trace matching, {cond}: recall vs 1-precision\n(one point per threshold)")
    ax.grid(alpha=0.3)
    ax.legend(title="method", loc="lower right")
    fig.tight_layout()
    save(fig, out)


def plot_stereo(path, dataset, out):
    rows = read_csv(path, ["method", "parallel_check", "precision", "recall"])
    methods = methods_in(rows)
    fig, axes = plt.subplots(1, 2, figsize=(13, 5), sharey=True)
    x = np.arange(len(methods))
    for ax, metric in zip(axes, ("precision", "recall")):
        for k, (check, label, alpha, hatch) in enumerate(
                [(False, "without parallel check", 0.45, "//"),
                 (True, "with parallel check", 1.0, "")]):
            vals = []
            for m in methods:
                r = [num(r[metric]) for r in rows if r["method"] == m and
                     truthy(r["parallel_check"]) == check]
                vals.append(r[0] if r else math.nan)
            allv = [num(r[metric]) for r in rows]
            v = np.asarray(vals) * (1 if np.nanmax(allv) > 1 else 100)
            cols = [method_style(m, methods)[0] for m in methods]
            bars = ax.bar(x + (k - 0.5) * 0.38, v, 0.38, color=cols, alpha=alpha, hatch=hatch,
                          edgecolor="black", linewidth=0.5)
            for b, val in zip(bars, v):
                if val == val:
                    ax.text(b.get_x() + b.get_width() / 2, val, f"{val:.0f}", ha="center",
                            va="bottom", fontsize=7)
        ax.set_xticks(x)
        ax.set_xticklabels(methods)
        ax.set_title(metric)
        ax.set_ylim(0, 112)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("%")
    axes[1].legend(handles=[Patch(facecolor="grey", alpha=0.45, hatch="//", label="without "
                                  "parallel check"),
                            Patch(facecolor="grey", label="with parallel check")],
                   loc="upper right", fontsize=8)
    fig.suptitle(f"Stereo matching on {dataset}: precision and recall per method "
                 f"(parallel check: |yL - yR| and disparity range)")
    fig.tight_layout()
    save(fig, out)


def grouped_bars(ax, groups, methods, value_of, scale=1.0):
    x = np.arange(len(groups))
    w = 0.8 / max(1, len(methods))
    for k, m in enumerate(methods):
        v = np.array([value_of(g, m) for g in groups], dtype=float) * scale
        ax.bar(x - 0.4 + (k + 0.5) * w, v, w, color=method_style(m, methods)[0], label=m,
               edgecolor="black", linewidth=0.4)
    ax.set_xticks(x)
    ax.set_xticklabels(groups)
    ax.grid(axis="y", alpha=0.3)


def plot_repeatability(path, out):
    rows = read_csv(path, ["condition", "method", "repeatability", "keypoints"])
    methods = methods_in(rows)
    conds = []
    for r in rows:
        if r["condition"] not in conds:
            conds.append(r["condition"])
    table = {(r["condition"], r["method"]): r for r in rows}
    rep_max = np.nanmax([num(r["repeatability"]) for r in rows])
    fig, axes = plt.subplots(2, 1, figsize=(12, 8), sharex=True)
    grouped_bars(axes[0], conds, methods, lambda c, m: num(table.get((c, m), {}).get(
        "repeatability")), 1.0 if rep_max > 1 else 100.0)
    axes[0].set_ylabel("repeatability [%]")
    axes[0].set_title("Detector repeatability per condition and method")
    axes[0].legend(ncol=len(methods), fontsize=8, loc="upper right")
    axes[0].set_ylim(0, 110)
    grouped_bars(axes[1], conds, methods, lambda c, m: num(table.get((c, m), {}).get(
        "keypoints")))
    axes[1].set_ylabel("key points [count]")
    axes[1].set_xlabel("condition")
    axes[1].set_title("Number of key points")
    fig.tight_layout()
    save(fig, out)


def plot_error_analysis(path, out):
    rows = read_csv(path, ["variant", "response_frac_bits", "keypoint_agreement",
                           "descriptor_bit_agreement", "recall_fixed", "recall_float",
                           "precision_fixed", "precision_float"])
    rows.sort(key=lambda r: (num(r["response_frac_bits"]), r["variant"]))
    labels = [f"{r['variant']}\n({r['response_frac_bits']} frac bits)" for r in rows]
    x = np.arange(len(rows))
    fig, axes = plt.subplots(1, 2, figsize=(14, 5.5))
    for key, lab, c, ls in [("keypoint_agreement", "key-point agreement", "#1f5fbf", "-"),
                            ("descriptor_bit_agreement", "descriptor bit agreement", "#2ca02c",
                             "-")]:
        axes[0].plot(x, pct([num(r[key]) for r in rows]), ls, color=c, marker="o", label=lab)
    axes[0].set_title("Fixed point vs float: agreement of the two datapaths")
    axes[0].set_ylabel("agreement [%]")
    for key, lab, c, ls in [("recall_fixed", "recall, fixed", "#1f5fbf", "-"),
                            ("recall_float", "recall, float", "#1f5fbf", "--"),
                            ("precision_fixed", "precision, fixed", "#e07b00", "-"),
                            ("precision_float", "precision, float", "#e07b00", "--")]:
        axes[1].plot(x, pct([num(r[key]) for r in rows]), ls, color=c, marker="o", label=lab)
    axes[1].set_title("Trace matching quality, fixed vs float datapath")
    axes[1].set_ylabel("%")
    for ax in axes:
        ax.set_xticks(x)
        ax.set_xticklabels(labels, fontsize=8)
        ax.set_xlabel("fixed-point variant")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        lo = min(line.get_ydata().min() for line in ax.get_lines())
        ax.set_ylim(max(0, lo - 5 - 0.1 * (100 - lo)), 101)
    fig.suptitle("Error analysis of the fixed-point datapath (paper Section 4.1)")
    fig.tight_layout()
    save(fig, out)


def load_image(path):
    import cv2
    img = cv2.imread(path, cv2.IMREAD_COLOR)
    if img is None:
        raise ValueError(f"cannot read image {path}")
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


def plot_pair(d, pair, method, rows, out):
    a = load_image(os.path.join(d, pair["image0"]))
    b = load_image(os.path.join(d, pair["image1"]))
    gap = 10
    h = max(a.shape[0], b.shape[0])
    canvas = np.full((h, a.shape[1] + gap + b.shape[1], 3), 255, dtype=np.uint8)
    canvas[:a.shape[0], :a.shape[1]] = a
    canvas[:b.shape[0], a.shape[1] + gap:] = b
    off = a.shape[1] + gap
    good = [((num(r["x0"]), num(r["y0"])), (num(r["x1"]) + off, num(r["y1"])))
            for r in rows if truthy(r["correct"])]
    bad = [((num(r["x0"]), num(r["y0"])), (num(r["x1"]) + off, num(r["y1"])))
           for r in rows if not truthy(r["correct"])]
    scale = min(1.0, 1600 / canvas.shape[1])
    fig = plt.figure(figsize=(canvas.shape[1] * scale / 100, canvas.shape[0] * scale / 100 + 0.9))
    ax = fig.add_axes([0, 0, 1, canvas.shape[0] * scale / 100 / fig.get_figheight()])
    ax.imshow(canvas, interpolation="bilinear")
    lw = 0.9 if len(rows) < 300 else 0.5
    for segs, col in ((bad, "#ff2020"), (good, "#20d020")):
        if segs:
            ax.add_collection(LineCollection(segs, colors=col, linewidths=lw, alpha=0.85))
            pts = np.array(segs).reshape(-1, 2)
            ax.plot(pts[:, 0], pts[:, 1], "o", color=col, markersize=1.5)
    ax.set_xlim(0, canvas.shape[1])
    ax.set_ylim(h, 0)
    ax.axis("off")
    kind = pair["kind"].strip()
    names = ("left", "right") if kind == "stereo" else ("image 0 (previous)", "image 1 (current)")
    n = len(rows)
    prec = 100.0 * len(good) / n if n else math.nan
    fig.text(0.01, 0.985, f"{'Stereo' if kind == 'stereo' else 'Trace'} matching, "
             f"{pair['name']}, method {method}: {n} matches, {len(good)} correct (green), "
             f"{len(bad)} wrong (red), precision {prec:.1f} %", va="top", fontsize=10)
    fig.text(0.01, 0.94, f"{names[0]}: {pair['image0']}    |    {names[1]}: {pair['image1']}",
             va="top", fontsize=8, color="#444")
    save(fig, out)


def flatten(obj, prefix=""):
    if isinstance(obj, dict):
        out = []
        for k, v in obj.items():
            out += flatten(v, f"{prefix}.{k}" if prefix else str(k))
        return out
    if isinstance(obj, list) and obj and all(not isinstance(v, (dict, list)) for v in obj):
        return [(prefix, ", ".join(_fmt(v) for v in obj))]
    if isinstance(obj, list):
        out = []
        for i, v in enumerate(obj):
            out += flatten(v, f"{prefix}[{i}]")
        return out
    return [(prefix, obj)]


def csv_details(page, path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if rows:
        page.table(rows[0], rows[1:], details=f"{os.path.basename(path)} ({len(rows) - 1} rows)")


def cmd_eval(d):
    page = Page(f"binofeat-eval: {os.path.basename(os.path.abspath(d))}")
    page.h2("Summary")
    sp = os.path.join(d, "summary.json")
    if os.path.isfile(sp):
        try:
            with open(sp) as f:
                page.table(["key", "value"], flatten(json.load(f)))
        except (OSError, ValueError) as e:
            page.note(f"summary.json unreadable: {e}")
    else:
        page.note("summary.json not found: summary table skipped")

    page.h2("Trace matching: recall vs 1-precision (paper Figure 10)")
    curves = sorted(glob.glob(os.path.join(d, "curves_*.csv")))
    if not curves:
        page.note("no curves_<condition>.csv found: recall / 1-precision curves skipped")
    for c in curves:
        cond = os.path.basename(c)[len("curves_"):-4]
        out = os.path.join(d, f"curve_{cond}.png")
        attempt(page, os.path.basename(c), lambda: (plot_curve(c, cond, out), page.picture(
            out, f"{cond}: each point is one Hamming threshold; fixed and float are the model's "
                 f"two datapaths, the others OpenCV."), csv_details(page, c)))

    page.h2("Stereo matching: precision and recall")
    stereo = sorted(glob.glob(os.path.join(d, "stereo_*.csv")))
    if not stereo:
        page.note("no stereo_<dataset>.csv found: stereo bar charts skipped")
    for s in stereo:
        ds = os.path.basename(s)[len("stereo_"):-4]
        out = os.path.join(d, f"stereo_{ds}.png")
        attempt(page, os.path.basename(s), lambda: (plot_stereo(s, ds, out), page.picture(
            out, f"{ds}: hatched = without, solid = with the parallel (epipolar) check."),
            csv_details(page, s)))

    for name, title, fn, caption in [
            ("repeatability", "Repeatability", plot_repeatability,
             "Share of key points found again under each condition, and how many there are."),
            ("error_analysis", "Fixed-point error analysis", plot_error_analysis,
             "Agreement of the fixed-point datapath with the float reference, and the matching "
             "quality of both, per fixed-point variant.")]:
        page.h2(title)
        src, out = os.path.join(d, name + ".csv"), os.path.join(d, name + ".png")
        if not os.path.isfile(src):
            page.note(f"{name}.csv not found: {name}.png skipped")
            continue
        attempt(page, f"{name}.csv", lambda: (fn(src, out), page.picture(out, caption),
                                              csv_details(page, src)))

    page.h2("Match examples (paper Figures 9 and 11)")
    pp = os.path.join(d, "pairs.csv")
    if not os.path.isfile(pp):
        page.note("pairs.csv not found: match pictures skipped")
    else:
        try:
            pairs = read_csv(pp, ["name", "kind", "image0", "image1"])
        except (OSError, ValueError) as e:
            pairs = []
            page.note(f"pairs.csv unreadable: {e}")
        for pair in pairs:
            mp = os.path.join(d, f"matches_{pair['name']}.csv")
            if not os.path.isfile(mp):
                page.note(f"matches_{pair['name']}.csv not found: pair {pair['name']} skipped")
                continue
            try:
                rows = read_csv(mp, ["method", "x0", "y0", "x1", "y1", "correct"])
            except (OSError, ValueError) as e:
                page.note(f"matches_{pair['name']}.csv unreadable: {e}")
                continue
            for m in methods_in(rows):
                out = os.path.join(d, f"pair_{pair['name']}_{m}.png")
                sel = [r for r in rows if r["method"] == m]
                attempt(page, f"pair {pair['name']} / {m}", lambda: (
                    plot_pair(d, pair, m, sel, out),
                    page.picture(out, f"{pair['name']} ({pair['kind']}), {m}: green = correct, "
                                      f"red = wrong.")))
    page.write(os.path.join(d, "report.html"))
    return page


USAGE = "usage: report.py run DIR | report.py eval DIR"


def main(argv):
    if len(argv) != 3 or argv[1] not in ("run", "eval"):
        print(USAGE, file=sys.stderr)
        return 2
    d = argv[2]
    try:
        if not os.path.isdir(d):
            raise ReportError(f"{d}: no such directory")
        page = cmd_run(d) if argv[1] == "run" else cmd_eval(d)
    except ReportError as e:
        print(f"report.py: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"report.py: {e}", file=sys.stderr)
        return 1
    print(f"{os.path.join(d, 'report.html')}: {len(page.pictures)} pictures, "
          f"{len(page.notes)} notes")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
