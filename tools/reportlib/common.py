"""Shared pieces of the report tool: the HTML page, CSV reading, method styles, saving."""
import csv
import errno
import html
import json
import math
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 110
METHOD_STYLE = {  # colour, line style, width: the two datapaths of the model stand out.
    "fixed": ("#1f5fbf", "-", 2.4), "float": ("#e07b00", "--", 2.0),
    "ORB": ("#2ca02c", "-", 1.3), "SIFT": ("#9467bd", "-", 1.3),
    "AKAZE": ("#8c564b", "-", 1.3), "BRISK": ("#e377c2", "-", 1.3)}
EXTRA_COLOURS = ["#17becf", "#bcbd22", "#7f7f7f", "#d62728", "#393b79", "#637939"]


class ReportError(Exception):
    """A fatal input problem: reported as one line on stderr, exit status 1."""


CSS = """body{font-family:sans-serif;max-width:1200px;margin:1em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #bbb;padding:2px 8px;
text-align:left}th{background:#eee}td.num{text-align:right;font-family:monospace}
img{max-width:100%;border:1px solid #ddd}figure{margin:1em 0}figcaption{color:#555}
.note{background:#fff4d6;border-left:4px solid #e0a800;padding:4px 8px}"""


class Page:
    """An HTML page built part by part; extra_css follows the shared CSS (so it can override)."""

    def __init__(self, title, extra_css=""):
        self.title, self.parts, self.notes, self.pictures = title, [], [], []
        self.extra_css = extra_css

    def h2(self, text):
        self.parts.append(f"<h2>{html.escape(text)}</h2>")

    def text(self, text):
        self.parts.append(f"<p>{html.escape(text)}</p>")

    def html(self, fragment):
        """An HTML fragment the caller has escaped."""
        self.parts.append(fragment)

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
               f"{html.escape(self.title)}</title><style>{CSS}{self.extra_css}</style></head><body>"
               f"<h1>{html.escape(self.title)}</h1>{''.join(self.parts)}</body></html>\n")
        def put(temp):
            with open(temp, "w") as f:
                f.write(doc)
        write_whole(path, put)


def read_json(path, missing):
    """The JSON document at path; a ReportError naming the file if it is absent (`missing`
    says what the user should have) or cannot be read as JSON."""
    if not os.path.isfile(path):
        raise ReportError(f"{path}: {missing}")
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise ReportError(f"{path}: unreadable: {e}") from e


def write_whole(path, write):
    """write(temp) makes the file under a temporary name in path's folder, which then takes
    path's name: a reader sees the old file or the whole new one, and a failure leaves the old
    one. A full disk is a ReportError that names the file."""
    folder, name = os.path.split(path)
    temp = os.path.join(folder, f".{name}.binofeat-{os.getpid()}.tmp")
    try:
        write(temp)
        os.replace(temp, path)
    except OSError as e:
        if os.path.exists(temp):
            os.remove(temp)
        if e.errno in (errno.ENOSPC, errno.EDQUOT):
            raise ReportError(f"cannot write '{path}': the disk is full") from e
        raise


def _looks_numeric(v):
    return isinstance(v, str) and re.fullmatch(r"-?[\d.,]+(e[-+]?\d+)?( ?[%a-zA-Z/]+)?", v) is not None


def _fmt(v):
    if v is None:
        return "n/a"
    if isinstance(v, bool):
        return str(v).lower()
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


def save(fig, path, dpi=DPI):
    """The figure as a whole file (write_whole), in the format path's extension names."""
    fmt = os.path.splitext(path)[1].lstrip(".") or "png"
    try:
        write_whole(path, lambda temp: fig.savefig(temp, dpi=dpi, format=fmt))
    finally:
        plt.close(fig)


def attempt(page, what, fn, *args):
    """Run one picture; an unreadable optional input becomes a note instead of a failure."""
    try:
        fn(*args)
    except ReportError:
        raise
    except Exception as e:  # noqa: BLE001 - any bad optional input is reported, not fatal
        page.note(f"{what} skipped: {type(e).__name__}: {e}")


class Schema:
    """What a run's figures are: its stats_schema.json (binofeat-sim --list-stats), each figure
    a path pattern (`<name>` any key of a kind, `[]` an array's elements), a unit, the block
    that measures it and its meaning. A run without the file (an older one) has an empty
    schema: every lookup gives None."""

    def __init__(self, folder):
        self.figures = []
        path = os.path.join(folder, "stats_schema.json")
        if not os.path.isfile(path):
            return
        document = read_json(path, "not found")
        for figure in document.get("figures", []) if isinstance(document, dict) else []:
            pattern = re.sub(r"<[^>]*>", "\0", figure.get("path", ""))
            expression = "".join("[^\\[\\]]+?" if c == "\0" else re.escape(c) for c in pattern)
            self.figures.append((re.compile(expression), figure))

    def find(self, path):
        """The figure describing concrete path `path` (the first whose pattern matches)."""
        for expression, figure in self.figures:
            if expression.fullmatch(path):
                return figure
        return None

    def explain(self, path, fallback=""):
        """`unit: meaning` of the figure at `path`, or the fallback."""
        figure = self.find(path)
        if figure is None:
            return fallback
        unit = figure.get("unit") or ""
        return f"{unit}: {figure.get('description', '')}" if unit else figure.get("description", "")
