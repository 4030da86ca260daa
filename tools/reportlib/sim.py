"""`report.py run DIR`: pictures and a page from a binofeat-sim --out directory."""
import html
import math
import os
import re

import numpy as np

from .common import Page, ReportError, Schema, attempt, plt, read_json, save
from .vcd import Vcd

# Rows of the timeline (paper Figure 4): (stage in frames[].stages, image side or None).
# The rectifier and the feature extractor carry the spans of the left and right image as
# sub-objects "L" and "R"; they are drawn as separate rows.
TIMELINE_ROWS = [("capture_L", None), ("capture_R", None), ("rectifier", "L"),
                 ("rectifier", "R"), ("feature_extractor", "L"), ("feature_extractor", "R"),
                 ("match_executor", None), ("dma", None), ("arm", None), ("ethernet", None)]
# Pipeline order of the blocks (stats.json stages, VCD scopes, buffer names).
PIPELINE = ["camera", "capture", "frame_buffers", "ddr", "rectifier", "feature_extractor",
            "multi_buffer", "match_executor", "tx_fifo", "dma", "arm", "ethernet"]


class Run:
    def __init__(self, d, stats):
        self.dir, self.s = d, stats
        self.schema = Schema(d)  # the figures' units and meanings (stats_schema.json)
        cfg = stats.get("config", {})
        self.mhz = float(cfg.get("soc.pl_clock_mhz", 100) or 100)
        self.mode = stats.get("mode") or cfg.get("soc.mode", "binocular")

    def ms(self, cycles):
        return np.asarray(cycles, dtype=float) / (self.mhz * 1e3)


def is_done(f):
    """A frame that left the SoC (in-flight frames have done_cycle null and done false)."""
    return f.get("done", True) is not False and f.get("done_cycle") is not None and \
        f.get("latency_cycles") is not None


def row_name(row):
    stage, side = row
    return stage if side is None else f"{stage} {side}"


def frame_label(row, frame, mode):
    stage, side = row
    if side is not None:
        return f"{frame}{side}"
    if stage.endswith("_L"):
        return f"{frame}L"
    if stage.endswith("_R"):
        return f"{frame}R"
    if stage == "match_executor":
        if mode == "monocular":
            return f"{frame}T"
        return f"{frame}S" if frame == 0 else f"{frame}T/S"
    return str(frame)


def span_of(f, row):
    """(start, end) of one timeline row of a frame, or None; end None while still running."""
    stage, side = row
    se = f.get("stages", {}).get(stage)
    if not isinstance(se, dict):
        return None
    if side is not None:
        se = se.get(side)
        if not isinstance(se, dict):
            return None
    s, e = se.get("start"), se.get("end")
    if s is None:
        return None
    if e is None or e < s:
        return (s, None)
    return (s, e)


def plot_timeline(run, out):
    frames = run.s.get("frames", [])
    rows = [r for r in TIMELINE_ROWS if any(span_of(f, r) for f in frames)]
    if not rows:
        raise ValueError("stats.json has no per-frame stage times")
    sim_end = run.s.get("simulated_cycles", 0) or 0
    bars = []  # (row index, frame, start, end, row, still running) in cycles
    for f in frames:
        for i, r in enumerate(rows):
            sp = span_of(f, r)
            if sp is None:
                continue
            s, e = sp
            if e is None:  # started, not finished when the run ended
                if s < sim_end:
                    bars.append((i, f["frame"], s, sim_end, r, True))
            elif e > s:
                bars.append((i, f["frame"], s, e, r, False))
    if not bars:
        raise ValueError("no frame has a stage with a non-empty span")
    t_end = max(sim_end, max(b[3] for b in bars))
    done = [f for f in frames if is_done(f)]
    zoom = None
    if len(done) >= 4:  # three extraction periods of the steady state, as the paper draws it
        j = done[1] if len(done) >= 5 else done[0]
        k = next((f for f in done if f["frame"] == j["frame"] + 2), done[-1])
        fe_j = span_of(j, ("feature_extractor", "L")) or span_of(j, ("feature_extractor", None))
        fe_k = [span_of(k, ("feature_extractor", side)) for side in ("R", "L", None)]
        fe_k = [sp for sp in fe_k if sp and sp[1] is not None]
        if fe_j and fe_k:
            zoom = (fe_j[0], max(fe_k[0][1], k["done_cycle"]), j["frame"], k["frame"])
    panels = [(0, t_end, "whole run")] + ([(zoom[0], zoom[1], "zoom")] if zoom else [])
    fig, axes = plt.subplots(len(panels), 1, figsize=(14, 3.0 + 3.2 * len(panels)), squeeze=False)
    cmap = plt.get_cmap("tab10")
    for ax, (x0, x1, kind) in zip(axes[:, 0], panels):
        x0ms, x1ms = float(run.ms(x0)), float(run.ms(x1))
        span = max(x1ms - x0ms, 1e-9)
        ax.set_xlim(x0ms - 0.01 * span, x1ms + 0.01 * span)
        fig.canvas.draw()
        pts_per_ms = ax.get_window_extent().width / span  # display points per ms (dpi 72 pt)
        pts_per_ms *= 72.0 / fig.dpi
        for i, frame, s, e, r, running in bars:
            sm, em = float(run.ms(s)), float(run.ms(e))
            if em < x0ms or sm > x1ms:
                continue
            w = max(em - sm, 0.004 * span)
            ax.barh(i, w, left=sm, height=0.7, color=cmap(frame % 10), edgecolor="black",
                    linewidth=0.5, hatch="//" if running else None, alpha=0.6 if running else 1)
            label = frame_label(r, frame, run.mode)
            fs = 8 if kind == "zoom" else 7
            need = (0.62 * fs * len(label) + 2) / pts_per_ms  # label width in ms
            vs, ve = max(sm, x0ms), min(sm + w, x1ms)
            if ve - vs >= need:
                ax.text((vs + ve) / 2, i, label, ha="center", va="center", fontsize=fs)
            elif kind == "zoom" and ve + need < x1ms:
                ax.text(ve + 0.003 * span, i, label, ha="left", va="center", fontsize=fs)
            elif kind == "zoom" and vs - need > x0ms:
                ax.text(vs - 0.003 * span, i, label, ha="right", va="center", fontsize=fs)
        ax.set_yticks(range(len(rows)))
        ax.set_yticklabels([row_name(r) for r in rows])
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
                         "one bar per frame, coloured by frame number" +
                         ("\n(hatched: stages still running when the run ended)"
                          if any(b[5] for b in bars) else ""))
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
    ddr = run.s.get("ddr", {})
    # The memory's peak: the DDR3 device's (two transfers per clock), or the ideal model's rate.
    if "device" in ddr:
        peak = ddr["device"]["peak_MBps"] / 1e3
        peak_label = f"device peak {peak:.2f} GB/s ({ddr['device'].get('part', 'DDR3')})"
    elif cfg.get("ddr.bytes_per_cycle"):
        bpc = float(cfg["ddr.bytes_per_cycle"])
        peak = bpc * clk / 1e9
        peak_label = f"configured peak {peak:.2f} GB/s ({bpc:g} B/cycle x {run.mhz:g} MHz)"
    else:
        peak = None
    fig, ax = plt.subplots(figsize=(14, 4.5))
    t = run.ms(np.append(starts, starts[-1] + widths[-1]))
    ax.stairs(gbs, t, fill=True, alpha=0.35, color="#1f5fbf")
    ax.stairs(gbs, t, color="#1f5fbf", linewidth=0.8, label=f"DDR traffic (bins of {bin_c:g} "
              f"cycles = {float(run.ms(bin_c)) * 1e3:.3g} us)")
    mean = b.sum() / (widths.sum() / clk) / 1e9
    ax.axhline(mean, color="#1f5fbf", linestyle="--", linewidth=1, label=f"mean {mean:.3f} GB/s")
    top = float(np.max(gbs))
    if peak:
        ax.axhline(peak, color="red", linewidth=1.5, label=peak_label)
        top = max(top, peak)
    ax.set_ylim(0, top * 1.15)
    ax.set_xlim(0, float(t[-1]))
    ax.set_xlabel("simulated time [ms]")
    ax.set_ylabel("DDR bandwidth [GB/s]")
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
        rect = st["rectifier"]
        rect_start = rect.get("L", rect)["start"]
        marks = [f["first_pixel_cycle"], cap_end, rect_start, st["feature_extractor"]["end"],
                 st["match_executor"]["end"], f["done_cycle"]]
    except (KeyError, ValueError, TypeError):
        return None
    if any(m is None for m in marks):
        return None
    return [max(0, b - a) for a, b in zip(marks, marks[1:])]


def plot_latency(run, out):
    frames_all = run.s.get("frames", [])
    frames = [f for f in frames_all if is_done(f)]
    if not frames:
        raise ValueError("no completed frames")
    in_flight = len(frames_all) - len(frames)
    idx = np.array([f["frame"] for f in frames])
    lat = run.ms([f["latency_cycles"] for f in frames])
    fig, ax = plt.subplots(figsize=(12, 5))
    parts = [latency_parts(f) for f in frames]
    names = ["capture (DVP -> DDR)", "waiting in DDR ping-pong", "rectifier + feature_extractor",
             "match_executor", "DMA + ARM + Ethernet"]
    colours = ["#9ecae1", "#d9d9d9", "#1f5fbf", "#e07b00", "#2ca02c"]
    if all(p is not None for p in parts):
        bottom = np.zeros(len(frames))
        for k in range(len(names)):
            h = run.ms([p[k] for p in parts])
            ax.bar(idx, h, 0.7, bottom=bottom, color=colours[k], label=names[k])
            bottom += h
    else:
        ax.bar(idx, lat, 0.7, color="#1f5fbf", label="latency")
    dist = run.s.get("latency_cycles") or {}
    mean_c = dist.get("mean")
    if mean_c is None:
        mean_c = float(np.mean([f["latency_cycles"] for f in frames]))
    mean = float(run.ms(mean_c))
    ax.axhline(mean, color="black", linestyle="--", linewidth=1, label=f"mean {mean:.2f} ms")
    if dist.get("p95") is not None:
        p95 = float(run.ms(dist["p95"]))
        ax.axhline(p95, color="#7f7f7f", linestyle="-.", linewidth=1, label=f"p95 {p95:.2f} ms")
    period = run.s.get("frame_period_cycles")
    if period:
        ax.axhline(float(run.ms(period)), color="red", linestyle=":", linewidth=1.2,
                   label=f"frame period {float(run.ms(period)):.3f} ms")
    if len(frames) <= 30:
        for i, v in zip(idx, lat):
            ax.text(i, v, f"{v:.2f}", ha="center", va="bottom", fontsize=7)
    ax.set_xlabel("frame (processed frame number)" +
                  (f"; {in_flight} frame(s) still in flight at the end not shown"
                   if in_flight else ""))
    ax.set_ylabel("latency [ms]")
    sec = ax.secondary_yaxis("right", functions=(lambda m: m * run.mhz / 1e3,
                                                 lambda c: c * 1e3 / run.mhz))
    sec.set_ylabel("latency [M cycles]")
    ax.set_xticks(idx if len(idx) <= 30 else ax.get_xticks())
    ax.set_ylim(0, float(max(lat.max(), mean)) * 1.3)
    ax.set_title("Per-frame latency: first pixel from the camera -> last result sent on Ethernet")
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)),
                   key=lambda i: (labels[i].startswith(("mean", "p95", "frame")), i))
    ax.legend([handles[i] for i in order], [labels[i] for i in order], loc="upper left",
              fontsize=8, ncol=2)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    save(fig, out)


def _num(v):
    """A finite float, or None (stats.json writes null for figures that do not exist)."""
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _cycles(run, v):
    """'N cycles' and 'M ms' for a cycle count that may be null."""
    v = _num(v)
    if v is None:
        return "n/a", ""
    return f"{v:,.0f} cycles", f"{float(run.ms(v)):.4f} ms"


def _fps(v):
    v = _num(v)
    return "n/a" if v is None else f"{v:.3f}"


def _pct(v):
    v = _num(v)
    return "n/a" if v is None else f"{100 * v:.2f} %"


def summary_rows(run):
    s, ms = run.s, run.ms
    lat = s.get("latency_cycles") or {}
    ddr = s.get("ddr", {})
    sim = s.get("simulator", {})
    cfg = s.get("config", {})
    cyc = s.get("simulated_cycles", 0) or 0
    status = s.get("status", "n/a")
    rows = [("status", status, s.get("reason") or ""),
            ("input", s.get("input", "n/a"), ""),
            ("mode / clock", f"{run.mode}, {run.mhz:g} MHz",
             f"{cfg['camera.mode']} cameras" if cfg.get("camera.mode") else "")]
    measured = s.get("measured_at")
    rows.append(("fps (at the bottleneck)", _fps(s.get("fps")),
                 f"frames/s, measured at {measured}" if measured else "frames/s"))
    rows.append(("exit_fps (results leaving the SoC)", _fps(s.get("exit_fps")), "frames/s"))
    rows.append(("bottleneck", s.get("bottleneck") or "n/a", ""))
    steady = s.get("steady_state")
    because = s.get("not_steady_because") or []
    rows.append(("steady_state", "n/a" if steady is None else ("yes" if steady else "no"),
                 "; ".join(str(b) for b in because)))
    win = s.get("window") or {}
    if win and (win.get("first_frame", -1) or 0) >= 0 and win.get("end_cycle"):
        rows.append(("measurement window",
                     f"frames {win.get('first_frame')}..{win.get('last_frame')}",
                     f"cycles {win.get('start_cycle', 0):,}..{win.get('end_cycle', 0):,} "
                     f"({float(ms(win.get('start_cycle', 0))):.3f}.."
                     f"{float(ms(win.get('end_cycle', 0))):.3f} ms)"))
    else:
        rows.append(("measurement window", "n/a", "no frame finished inside a window"))
    period = _num(s.get("frame_period_cycles"))
    rows.append(("frame period", f"{period:,.1f} cycles" if period else "n/a",
                 f"{float(ms(period)):.4f} ms" if period else ""))
    rows.append(("latency samples", lat.get("samples", "n/a"), "completed frames"))
    for k in ("p50", "p95", "p99", "min", "mean", "max", "stdev"):
        if k in lat or k in ("p50", "p95", "p99", "mean"):
            v, other = _cycles(run, lat.get(k))
            rows.append((f"latency {k}", v, other))
    rows += [("simulated time", f"{cyc:,} cycles", f"{float(ms(cyc)):.3f} ms"),
             ("frames processed", s.get("frames_processed", "n/a"), ""),
             ("frames in flight at the end", s.get("frames_in_flight", "n/a"), "")]
    drops = s.get("drops")
    if isinstance(drops, dict):
        for k, v in drops.items():
            rows.append((f"dropped: {k}", v, ""))
    else:  # older stats.json
        rows += [("frames dropped (cameras)", s.get("frames_dropped", "n/a"), ""),
                 ("records dropped (multi buffer full)", s.get("records_dropped", "n/a"), "")]
    rows += [("matches sent", s.get("matches", "n/a"), ""),
             ("DDR utilisation", _pct(ddr.get("utilisation")),
              f"{ddr.get('bytes_read', 0):,} B read, {ddr.get('bytes_written', 0):,} B written")]
    wall = _num(sim.get("wall_seconds"))
    rows += [("simulator wall time", f"{wall:.3f} s" if wall is not None else "n/a",
              f"simulated / wall time = {float(ms(cyc)) / 1e3 / wall:.3g}" if wall else ""),
             ("simulator speed",
              f"{_num(sim.get('simulated_cycles_per_second')) or math.nan:.3g} cycles/s",
              f"{_num(sim.get('frames_per_wall_second')) or 0.0:.3g} frames/s")]
    for k, v in sorted(s.get("counters", {}).items()):
        rows.append((f"counter {k}", v, run.schema.explain(f"counters.{k}")))
    return rows


def stage_rows(run):
    stages = run.s.get("stages", {})
    bottleneck = run.s.get("bottleneck")
    rows = []
    for k in sorted(stages, key=_pipeline_rank):
        v = stages[k] if isinstance(stages[k], dict) else {}
        stalls = v.get("stalled_cycles")
        if isinstance(stalls, dict):
            stall = ", ".join(f"{q}: {c:,}" for q, c in stalls.items()) or "none"
        else:
            stall = "n/a"
        dur = v.get("duration_cycles") or {}
        rows.append((k + (" (bottleneck)" if k == bottleneck else ""),
                     v.get("busy_cycles", 0), _pct(v.get("utilisation")),
                     _pct(v.get("window_utilisation")), _fps(v.get("rate_fps")),
                     _fps(v.get("capacity_fps")), stall,
                     _cycles(run, dur.get("mean"))[0] if dur else "n/a",
                     _cycles(run, dur.get("p95"))[0] if dur else "n/a"))
    return rows


def cmd_run(d):
    stats_path = os.path.join(d, "stats.json")
    stats = read_json(stats_path, "not found (expected a binofeat-sim --out directory)")
    if not isinstance(stats, dict):
        raise ReportError(f"{stats_path}: not a JSON object")
    run = Run(d, stats)
    page = Page(f"binofeat-sim run: {os.path.basename(os.path.abspath(d))}")
    page.h2("Summary")
    status = stats.get("status")
    if status is not None and status != "ok":
        page.note(f"the run did not finish normally: status {status}"
                  + (f": {stats['reason']}" if stats.get("reason") else ""))
    page.table(["quantity", "value", "other units / detail"], summary_rows(run))
    page.h2("Per-stage utilisation")
    page.text("utilisation: busy cycles / simulated cycles; window utilisation, rate and "
              "capacity: over the measurement window (capacity = fps the block could pass if "
              "never starved or blocked); stalled cycles: time blocked per downstream queue; "
              "duration: start to end of one frame in the block.")
    page.table(["stage", "busy cycles", "utilisation", "window utilisation", "rate fps",
                "capacity fps", "stalled cycles", "duration mean", "duration p95"],
               stage_rows(run))
    page.h2("Schedule (paper Figure 4)")
    p = os.path.join(d, "timeline.png")
    attempt(page, "timeline.png", lambda: (plot_timeline(run, p), page.picture(
        p, "One row per stage, one bar per frame from its start to its end cycle; the "
           "rectifier and the feature_extractor have a row for the left (L) and right (R) image "
           "(kL / kR: left / right image of frame k; kT/S: trace and stereo matching of frame k "
           "in the match_executor; frame 0 has no trace match). The lower panel zooms into three "
           "extraction periods of the steady state.")))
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
    def buffer_unit(name):
        figure = run.schema.find(f"buffers.{name}.capacity")
        return figure.get("unit", "") if figure else ""
    page.table(["buffer", "unit", "capacity", "max", "mean"],
               [(k, buffer_unit(k), v.get("capacity"), v.get("max"), v.get("mean"))
                for k, v in sorted(stats.get("buffers", {}).items())], details="buffer table")
    page.h2("DDR bandwidth")
    p = os.path.join(d, "ddr_bandwidth.png")
    if "ddr_timeline" in stats:
        attempt(page, "ddr_bandwidth.png", lambda: (plot_ddr(run, p), page.picture(
            p, "DDR bytes per bin (reads and writes of all AXI ports) as GB/s; red line: the "
               "peak of the memory (the DDR3 device's, or ddr.bytes_per_cycle x PL clock with the ideal model).")))
    else:
        page.note("stats.json has no ddr_timeline: DDR bandwidth picture skipped")
    page.h2("Latency")
    p = os.path.join(d, "latency.png")
    attempt(page, "latency.png", lambda: (plot_latency(run, p), page.picture(
        p, "Latency of every completed frame, split at the stage boundaries of stats.json "
           "(frames still in flight at the end of the run are left out).")))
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
