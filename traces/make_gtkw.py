#!/usr/bin/python3
"""Writes a GTKWave save file that groups every signal of a binofeat-sim trace.vcd by block.

usage: traces/make_gtkw.py TRACE.vcd OUT.gtkw
The shipped traces/soc.gtkw was made from a small binocular run (binofeat-sim --quiet --frames 3
--vcd --set soc.width=160 --set soc.height=120 --out /tmp/gtkw_run); regenerate it when the set
of probes or the block names change. Open a run with: gtkwave o/trace.vcd traces/soc.gtkw
"""
import sys

ORDER = ["camera_L", "camera_R", "capture_L", "capture_R", "frame_buffers", "ddr", "rectifier",
         "feature_extractor", "multi_buffer", "match_executor", "tx_fifo", "dma", "arm",
         "ethernet"]
TITLES = {"camera_L": "Camera L (DVP)", "camera_R": "Camera R (DVP)", "capture_L": "Capture L",
          "capture_R": "Capture R", "frame_buffers": "DDR ping-pong banks (0 free 1 writing 2 ready 3 reading)",
          "ddr": "AXI interconnect + DDR", "rectifier": "Rectifier",
          "feature_extractor": "Feature extractor",
          "multi_buffer": "Multi buffer (state 0 free 1 writing 2 full 3 reading)",
          "match_executor": "Match executor (FSM 0 idle 1 load 2 running 3 transport 4 clear)",
          "tx_fifo": "Tx FIFO", "dma": "DMA", "arm": "ARM APU", "ethernet": "Ethernet MAC"}


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: make_gtkw.py TRACE.vcd OUT.gtkw")
    scope, signals = [], {}
    with open(sys.argv[1]) as f:
        for line in f:
            t = line.split()
            if not t:
                continue
            if t[0] == "$scope":
                scope.append(t[2])
            elif t[0] == "$upscope":
                scope.pop()
            elif t[0] == "$var":
                width, name = int(t[2]), t[4]
                block = scope[1] if len(scope) > 1 else scope[0]
                full = ".".join(scope + [name]) + (f"[{width - 1}:0]" if width > 1 else "")
                signals.setdefault(block, []).append((full, width))
            elif t[0] == "$enddefinitions":
                break
    out = ["[*] BinoFeat SoC: signals grouped by block", '[dumpfile] "trace.vcd"', "[timestart] 0", "[size] 1600 1000", "[sst_width] 220", "[signals_width] 320"]
    for block in ORDER + sorted(set(signals) - set(ORDER)):
        if block not in signals:
            continue
        out += ["@200", "-" + TITLES.get(block, block)]
        for full, width in signals[block]:
            out += ["@28" if width == 1 else "@24", full]
    with open(sys.argv[2], "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
