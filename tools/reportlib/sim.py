"""`report.py run DIR`: pictures and a page from a binofeat-sim --out directory."""
import html
import json
import math
import os
import re

import numpy as np

from .common import Page, ReportError, attempt, plt, save
from .vcd import Vcd

STAGES = ["capture_L", "capture_R", "rectify_L", "rectify_R", "extract_L", "extract_R",
          "match", "dma", "arm", "ethernet"]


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
            what = ("(kL) overlaps trace matching of frame k-1 (kT)" if run.mode == "monocular"
                    else "(kL, kR) overlaps matching of frame k-1 (T = trace, S = stereo)")
            ax.set_title(f"Zoom on the extraction of frames {zoom[2]}..{zoom[3]}: extraction of "
                         f"frame k {what}")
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
    t_start, t_end = vcd.first_time_s * 1e3, vcd.last_time_s * 1e3  # the traced window
    sim_end = float(run.ms(run.s.get("simulated_cycles", 0)))
    window = t_start > 0.01 * sim_end or t_end < 0.99 * sim_end
    fig, axes = plt.subplots(len(groups), 1, figsize=(16, 1.0 + 1.9 * len(groups)), sharex=True,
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
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.005, 1.0), frameon=False)
    axes[-1, 0].set_xlabel("simulated time [ms]")
    axes[-1, 0].set_xlim(t_start if window else 0, t_end)
    fig.suptitle("Buffer occupancy over time (trace.vcd), normalised to capacity from stats.json" +
                 (f"; VCD window {t_start:.2f}..{t_end:.2f} ms of a {sim_end:.2f} ms run"
                  if window else ""))
    fig.tight_layout()
    save(fig, out)
    if unknown:
        page.note("no capacity in stats.json for " + ", ".join(sorted(set(unknown))) +
                  ": plotted in raw entries")


def plot_buffers_stats(run, out):
    buffers = run.s.get("buffers", {})
    if not buffers:
        raise ValueError("stats.json has no buffers")
    names = sorted(buffers, key=_pipeline_rank)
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
    ax.legend(loc="upper center")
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
              f"cycles = {float(run.ms(bin_c)) * 1e3:.3g} us)")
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
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda i: (labels[i].startswith(("mean", "frame")), i))
    ax.legend([handles[i] for i in order], [labels[i] for i in order], loc="upper left",
              fontsize=8, ncol=2)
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
              f"simulated / wall time = {float(ms(cyc)) / 1e3 / wall:.3g}" if wall else ""),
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
    page.table(["quantity", "value", "other units / detail"], summary_rows(run))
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
           " no trace match). The lower panel zooms into three extraction periods of the steady state.")))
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
