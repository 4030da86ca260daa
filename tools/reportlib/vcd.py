"""A VCD reader (IEEE 1364 four-state subset as written by SystemC: scalars, vectors, reals)."""
import math
import re

import numpy as np

from .common import ReportError


class Vcd:
    """Header (timescale, scoped signal names) and, on demand, the changes of chosen signals."""

    def __init__(self, path):
        self.path = path
        self.timescale_s = 1e-12
        self.signals = {}  # "soc.rectifier.line_buffer_rows" -> (id code, width)
        self._body_offset = 0
        self.first_time_s = self.last_time_s = None  # known after changes()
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
        now, first, in_comment = 0, None, False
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
                        first = now if first is None else first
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
        self.first_time_s = (first or 0) * self.timescale_s
        self.last_time_s = now * self.timescale_s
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
