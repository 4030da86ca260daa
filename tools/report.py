#!/usr/bin/python3
"""Pictures and an HTML page from a binofeat-sim run or a binofeat-eval directory.

    /usr/bin/python3 tools/report.py run DIR    # stats.json [+ trace.vcd] -> PNGs + DIR/report.html
    /usr/bin/python3 tools/report.py eval DIR   # binofeat-eval CSVs       -> PNGs + DIR/report.html
    /usr/bin/python3 tools/report.py sweep DIR  # binofeat-explore results -> PNGs + DIR/index.html

Only the Python standard library, numpy, matplotlib (Agg) and cv2 are used, so Debian's
python3-numpy, python3-matplotlib and python3-opencv are enough. File formats and the meaning of
every picture: docs/report.md.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reportlib.common import ReportError  # noqa: E402


USAGE = "usage: report.py run DIR | report.py eval DIR | report.py sweep DIR"


def main(argv):
    if len(argv) != 3 or argv[1] not in ("run", "eval", "sweep"):
        print(USAGE, file=sys.stderr)
        return 2
    d = argv[2]
    try:
        if not os.path.isdir(d):
            raise ReportError(f"{d}: no such directory")
        if argv[1] == "run":
            from reportlib.sim import cmd_run as cmd
        elif argv[1] == "sweep":
            from reportlib.sweep import cmd_sweep as cmd
        else:
            from reportlib.evaluation import cmd_eval as cmd
        page = cmd(d)
    except ReportError as e:
        print(f"report.py: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"report.py: {e}", file=sys.stderr)
        return 1
    name = "index.html" if argv[1] == "sweep" else "report.html"
    print(f"{os.path.join(d, name)}: {len(page.pictures)} pictures, "
          f"{len(page.notes)} notes")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

