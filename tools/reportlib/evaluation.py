"""`report.py eval DIR`: pictures and a page from a binofeat-eval output directory."""
import csv
import glob
import html
import json
import math
import os
import re

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.patches import Patch

from .common import (Page, _fmt, attempt, method_style, methods_in, num, plt, read_csv, save,
                     truthy)

def pct(values):
    """Fractions in [0, 1] as percent; values already above 1 are taken as percent."""
    a = np.asarray(values, dtype=float)
    return a if fmax(a, 0.0) > 1.0 else 100.0 * a


def fmax(values, default):
    """Largest finite value, or default when there is none (binofeat-eval writes null)."""
    a = np.asarray(values, dtype=float)
    a = a[np.isfinite(a)]
    return float(a.max()) if a.size else default


def fmin(values, default):
    a = np.asarray(values, dtype=float)
    a = a[np.isfinite(a)]
    return float(a.min()) if a.size else default


def no_matches(r):
    """A threshold that accepted nothing has no precision: it is not a point of the curve."""
    return num(r.get("correct")) == 0 and num(r.get("false")) == 0


def plot_curve(path, cond, out):
    rows = read_csv(path, ["method", "threshold", "recall", "one_minus_precision"])
    methods = methods_in(rows)
    fig, ax = plt.subplots(figsize=(7.5, 6))
    xmax = ymax = 0.0
    sx = 100.0 if fmax([num(r["one_minus_precision"]) for r in rows], 0.0) > 1 else 1.0
    sy = 100.0 if fmax([num(r["recall"]) for r in rows], 0.0) > 1 else 1.0
    for m in methods:
        pts = sorted((num(r["threshold"]), num(r["one_minus_precision"]) / sx,
                      num(r["recall"]) / sy) for r in rows if r["method"] == m and
                     not no_matches(r))
        x, y = [p[1] for p in pts], [p[2] for p in pts]
        c, ls, lw = method_style(m, methods)
        ax.plot(x, y, ls, color=c, linewidth=lw, marker="o", markersize=3, label=m)
        xmax, ymax = max(xmax, fmax(x, 0.0)), max(ymax, fmax(y, 0.0))
    ax.set_xlim(0, min(1.0, max(0.05, xmax * 1.08)))
    ax.set_ylim(0, min(1.0, max(0.05, ymax * 1.1)))
    ax.set_xlabel("1 - precision  (false / (correct + false))")
    ax.set_ylabel("recall  (correct / correspondences)")
    ax.set_title(f"Trace matching, {cond}: recall vs 1-precision\n(one point per threshold)")
    ax.grid(alpha=0.3)
    ax.legend(title="method", loc="best")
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
            v = np.asarray(vals) * (1 if fmax(allv, 0.0) > 1 else 100)
            cols = [method_style(m, methods)[0] for m in methods]
            bars = ax.bar(x + (k - 0.5) * 0.38, v, 0.38, color=cols, alpha=alpha, hatch=hatch,
                          edgecolor="black", linewidth=0.5)
            for b, val in zip(bars, v):
                ax.text(b.get_x() + b.get_width() / 2, val if val == val else 0,
                        f"{val:.0f}" if val == val else "n/a", ha="center", va="bottom",
                        fontsize=7)
        ax.set_xticks(x)
        ax.set_xticklabels(methods)
        ax.set_title(metric)
        ax.set_ylim(0, 112)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("precision, recall [%]")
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
    rep_max = fmax([num(r["repeatability"]) for r in rows], 0.0)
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


def variant_groups(names):
    """Runs of consecutive variants of one family (name without its trailing _<number>)."""
    groups, start = [], 0
    fam = [re.sub(r"_?\d+$", "", n) for n in names]
    for i in range(1, len(names) + 1):
        if i == len(names) or fam[i] != fam[start]:
            groups.append((start, i))
            start = i
    return groups


def plot_error_analysis(path, out):
    rows = read_csv(path, ["variant", "response_frac_bits", "keypoint_agreement",
                           "descriptor_bit_agreement", "recall_fixed", "recall_float",
                           "precision_fixed", "precision_float"])
    names = [r["variant"] for r in rows]  # file order: binofeat-eval groups the families
    x = np.arange(len(rows))
    fig, axes = plt.subplots(2, 1, figsize=(max(10, 0.9 * len(rows) + 4), 9), sharex=True)
    series = [
        (axes[0], "keypoint_agreement", "key-point agreement", "#1f5fbf", "-"),
        (axes[0], "descriptor_bit_agreement", "descriptor bit agreement (common key points)",
         "#2ca02c", "-"),
        (axes[1], "recall_fixed", "recall, fixed", "#1f5fbf", "-"),
        (axes[1], "recall_float", "recall, float", "#1f5fbf", "--"),
        (axes[1], "precision_fixed", "precision, fixed", "#e07b00", "-"),
        (axes[1], "precision_float", "precision, float", "#e07b00", "--")]
    for ax, key, lab, c, ls in series:
        y = pct([num(r[key]) for r in rows])
        for g, (a, b) in enumerate(variant_groups(names)):  # lines join one family only
            ax.plot(x[a:b], y[a:b], ls, color=c, marker="o", markersize=5,
                    label=lab if g == 0 else None)
    for i, n in enumerate(names):
        if n == "default":
            for ax in axes:
                ax.axvspan(i - 0.4, i + 0.4, color="#ffe9a8", zorder=0)
    axes[0].set_title("Agreement of the fixed-point datapath with the float reference")
    axes[0].set_ylabel("agreement [%]")
    axes[1].set_title("Trace matching quality, fixed vs float datapath")
    axes[1].set_ylabel("recall, precision [%]")
    axes[1].set_xticks(x)
    axes[1].set_xticklabels([f"{r['variant']}\n(response frac {r['response_frac_bits']})"
                             for r in rows], fontsize=8, rotation=35, ha="right")
    axes[1].set_xlabel("fixed-point variant (shaded: the default widths)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
        lo = min(fmin(line.get_ydata(), 100.0) for line in ax.get_lines())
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
    width_px = min(1600, max(1100, canvas.shape[1]))  # small images are enlarged, big shrunk
    img_w, img_h = width_px / 100, canvas.shape[0] * width_px / canvas.shape[1] / 100
    band = 0.6  # inches of title above the images
    fig = plt.figure(figsize=(img_w, img_h + band))
    ax = fig.add_axes([0, 0, 1, img_h / (img_h + band)])
    ax.imshow(canvas, interpolation="bilinear")
    many = len(rows) >= 300
    for segs, col, lw, alpha in ((bad, "#ff2020", 0.5 if many else 0.9, 0.55 if many else 0.85),
                                 (good, "#20d020", 0.9, 0.95)):
        if segs:
            ax.add_collection(LineCollection(segs, colors=col, linewidths=lw, alpha=alpha))
            pts = np.array(segs).reshape(-1, 2)
            ax.plot(pts[:, 0], pts[:, 1], "o", color=col, markersize=1.5)
    ax.set_xlim(0, canvas.shape[1])
    ax.set_ylim(h, 0)
    ax.axis("off")
    kind = pair["kind"].strip()
    names = ("left", "right") if kind == "stereo" else ("image 0 (previous)", "image 1 (current)")
    n = len(rows)
    prec = 100.0 * len(good) / n if n else math.nan
    top = 1 - 0.08 / (img_h + band)
    fig.text(0.01, top, f"{'Stereo' if kind == 'stereo' else 'Trace'} matching, "
             f"{pair['name']}, method {method}: {n} matches, {len(good)} correct (green), "
             f"{len(bad)} wrong (red), precision {prec:.1f} %", va="top", fontsize=11)
    fig.text(0.01, top - 0.3 / (img_h + band), f"{names[0]}: {pair['image0']}    |    {names[1]}: {pair['image1']}",
             va="top", fontsize=9, color="#444")
    save(fig, out, dpi=100)


def flatten(obj, prefix=""):
    """[(dotted key, scalar)]; a list of scalars becomes one comma-separated value."""
    if isinstance(obj, dict):
        out = []
        for k, v in obj.items():
            out += flatten(v, f"{prefix}.{k}" if prefix else str(k))
        return out
    if isinstance(obj, list) and all(not isinstance(v, (dict, list)) for v in obj):
        return [(prefix, ", ".join(_fmt(v) for v in obj))]
    if isinstance(obj, list):
        out = []
        for i, v in enumerate(obj):
            out += flatten(v, f"{prefix}[{i}]")
        return out
    return [(prefix, obj)]


def _record(v):
    """A dict that reads as one table row: at most two levels of nesting below it."""
    return isinstance(v, dict) and all(k.count(".") <= 1 for k, _ in flatten(v))


def json_tables(obj, path="", kv=None, tables=None):
    """Splits a JSON document into key/value rows and tables: a dict of records (e.g. one entry
    per method) or a list of records becomes a table with a row per record."""
    kv = [] if kv is None else kv
    tables = [] if tables is None else tables
    records = list(obj.items()) if isinstance(obj, dict) else (
        [(str(i), v) for i, v in enumerate(obj)] if isinstance(obj, list) else [])
    if records and all(_record(v) for _, v in records) and (
            isinstance(obj, list) or len(records) >= 2):
        cols = []
        for _, v in records:
            cols += [k for k, _ in flatten(v) if k not in cols]
        rows = [[name] + [dict(flatten(v)).get(c, "") for c in cols] for name, v in records]
        tables.append((path or "summary", ["#" if isinstance(obj, list) else "name"] + cols,
                       rows))
    elif isinstance(obj, dict):
        for k, v in obj.items():
            json_tables(v, f"{path}.{k}" if path else str(k), kv, tables)
    elif isinstance(obj, list) and any(isinstance(v, (dict, list)) for v in obj):
        for i, v in enumerate(obj):
            json_tables(v, f"{path}[{i}]", kv, tables)
    else:
        kv += flatten(obj, path)
    return kv, tables


def summary_section(page, doc):
    kv, tables = json_tables(doc)
    groups = {}
    for k, v in kv:
        groups.setdefault(k.split(".", 1)[0].split("[", 1)[0], []).append((k, v))
    short = [r for g in groups.values() if len(g) <= 12 for r in g]
    if short:
        page.table(["key", "value"], short)
    for g, rows in groups.items():
        if len(rows) > 12:
            page.table(["key", "value"], rows, details=f"{g} ({len(rows)} entries)")
    for title, header, rows in tables:
        page.parts.append(f"<h3>{html.escape(title)}</h3>")
        page.table(header, rows)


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
                summary_section(page, json.load(f))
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
