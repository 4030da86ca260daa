#!/usr/bin/python3
"""Pictures and an HTML page from a binofeat-sim run or a binofeat-eval directory.

    /usr/bin/python3 tools/report.py run DIR    # stats.json [+ trace.vcd] -> PNGs + DIR/report.html
    /usr/bin/python3 tools/report.py eval DIR   # binofeat-eval CSVs       -> PNGs + DIR/report.html
    /usr/bin/python3 tools/report.py sweep DIR [--reports]
                                                # binofeat-explore results -> PNGs + DIR/index.html
                                                # (--reports: every point's run report too)

Only the Python standard library, numpy, matplotlib (Agg) and cv2 are used, so Debian's
python3-numpy, python3-matplotlib and python3-opencv are enough. File formats and the meaning of
every picture: docs/report.md.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reportlib.common import ReportError  # noqa: E402


USAGE = "usage: report.py run DIR | report.py eval DIR | report.py sweep DIR [--reports]"


def main(argv):
    cmd = argv[1] if len(argv) > 1 else None
    args = argv[2:]
    flags = [a for a in args if a.startswith("--")]
    dirs = [a for a in args if not a.startswith("--")]
    allowed = {"--reports"} if cmd == "sweep" else set()
    if cmd not in ("run", "eval", "sweep") or len(dirs) != 1 or \
            any(f not in allowed for f in flags) or len(set(flags)) != len(flags):
        print(USAGE, file=sys.stderr)
        return 2
    d = dirs[0]
    try:
        if not os.path.isdir(d):
            raise ReportError(f"{d}: no such directory")
        if cmd == "run":
            from reportlib.sim import cmd_run as fn
        elif cmd == "sweep":
            from reportlib.sweep import cmd_sweep as fn
        else:
            from reportlib.evaluation import cmd_eval as fn
        page = fn(d, reports="--reports" in flags) if cmd == "sweep" else fn(d)
    except ReportError as e:
        print(f"report.py: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"report.py: {e}", file=sys.stderr)
        return 1
    name = "index.html" if cmd == "sweep" else "report.html"
    reports = f", {page.reports} run reports" if "--reports" in flags else ""
    print(f"{os.path.join(d, name)}: {len(page.pictures)} pictures, "
          f"{len(page.notes)} notes{reports}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

