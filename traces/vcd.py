"""Reads the VCD files the model writes (models/common/tracer.cpp: one declaration or change per
line, scalar changes as "0x"/"1x", vectors as "b1010 x"). Used by traces/make_gtkw.py,
scripts/same_outputs.py and tests/test_gtkwave.sh.
"""


class Vcd:
    """A trace: `signals` {id: (scope, name, width)} in declaration order (scope a list of the
    enclosing module names); `changes` [(time, id, value)] in file order, value the text after
    the "b" of a vector or the scalar's digit; `first` and `last` the first and last time stamps
    (None without any)."""

    def __init__(self):
        self.signals, self.changes = {}, []
        self.first = self.last = None

    def full_name(self, sid, with_width=False):
        scope, name, width = self.signals[sid]
        full = ".".join(scope + [name])
        return full + (f"[{width - 1}:0]" if with_width and width > 1 else "")


def read(path, definitions_only=False):
    """The trace in `path`; with `definitions_only`, its signals alone (reading stops at
    $enddefinitions)."""
    vcd, scope, at = Vcd(), [], 0
    with open(path, encoding="utf-8") as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            head = w[0]
            if head == "$scope":
                scope.append(w[2])
            elif head == "$upscope":
                scope.pop()
            elif head == "$var":
                vcd.signals[w[3]] = (list(scope), w[4], int(w[2]))
            elif head == "$enddefinitions":
                if definitions_only:
                    break
            elif head.startswith("#"):
                at = int(head[1:])
                vcd.first = at if vcd.first is None else vcd.first
                vcd.last = at
            elif head[0] in "bB" and len(w) == 2 and w[1] in vcd.signals:
                vcd.changes.append((at, w[1], head[1:]))
            elif head[0] in "01xzXZ" and head[1:] in vcd.signals:
                vcd.changes.append((at, head[1:], head[0]))
    return vcd
