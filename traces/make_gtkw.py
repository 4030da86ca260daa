#!/usr/bin/python3
"""Writes a GTKWave save file that groups every signal of a binofeat-sim trace.vcd by block.

usage: traces/make_gtkw.py [--mode binocular|monocular] [--zoom-ms MS] TRACE.vcd OUT.gtkw

The view opens at the trace's first time stamp with a window about MS wide (default 18 ms: the
first two frames of configs/paper.cfg, from the first pixel to the last result byte) and shows
the FSM, multi-buffer section, frame-bank and DDR port codes as names through the translate
filters in traces/filters/ (docs/tracing.md). The DDR port numbers differ between the modes; the
mode is taken from the trace (a right camera, capture or bank, or port S_AXI_HP1) unless given.

The shipped views were made from short runs of the presets and are regenerated when the set of
probes or the block names change:
  build/binofeat-sim --config configs/paper.cfg --frames 3 --vcd --quiet --out /tmp/bino
  traces/make_gtkw.py /tmp/bino/trace.vcd traces/soc.gtkw
  build/binofeat-sim --config configs/paper_mono.cfg --frames 3 --vcd --quiet --out /tmp/mono
  traces/make_gtkw.py /tmp/mono/trace.vcd traces/soc_monocular.gtkw
Open a run from the repository root with: gtkwave o/trace.vcd traces/soc.gtkw
"""
import argparse
import math
import os
import re

import vcd  # traces/vcd.py, beside this script

ORDER = ["camera_L", "camera_R", "capture_L", "capture_R", "frame_buffers", "ddr", "rectifier",
         "feature_extractor", "multi_buffer", "match_executor", "tx_fifo", "dma", "arm",
         "ethernet"]
TITLES = {"camera_L": "Camera L (DVP)", "camera_R": "Camera R (DVP)", "capture_L": "Capture L",
          "capture_R": "Capture R", "frame_buffers": "DDR ping-pong banks",
          "ddr": "AXI interconnect + DDR", "rectifier": "Rectifier",
          "feature_extractor": "Feature extractor", "multi_buffer": "Multi buffer sections",
          "match_executor": "Match executor", "tx_fifo": "Tx FIFO", "dma": "DMA",
          "arm": "ARM APU", "ethernet": "Ethernet MAC"}
# (block, signal name) -> translate filter file; "{mode}" is binocular or monocular.
FILTERS = [("frame_buffers", r"[LR]_bank\d+", "frame_buffer_bank.txt"),
           ("ddr", r"(read|write)_port", "ddr_port_{mode}.txt"),
           ("multi_buffer", r"section\d+_state", "multi_buffer_section.txt"),
           ("match_executor", r"fsm_state", "match_executor_fsm.txt")]
# Relative to the repository root (where README runs gtkwave); the [savefile] line lets GTKWave
# also find them beside the save file when it is started elsewhere.
FILTER_DIR = "traces/filters/"

# GTKWave 3.3 trace flags: decimal 0x04, binary 0x08, right-justified 0x20, blank (a comment
# row) 0x200, translated through a filter file 0x2000.
DEC, BIN, RJUSTIFY, BLANK, FTRANSLATED = 0x04, 0x08, 0x20, 0x200, 0x2000
WIDTH, HEIGHT, SST, SIGNALS = 1600, 1000, 200, 260
WAVE_PX = 1040  # the wave area's width in pixels at that size (measured with GTKWave 3.3.118)


def read_signals(path):
    """{block: [(name, full name with [msb:0], width)]}, the block a signal's module under soc."""
    trace, signals = vcd.read(path, definitions_only=True), {}
    for sid, (scope, name, width) in trace.signals.items():
        block = scope[1] if len(scope) > 1 else scope[0]
        signals.setdefault(block, []).append((name, trace.full_name(sid, with_width=True), width))
    return signals


def binocular(signals):
    if any(b in signals for b in ("camera_R", "capture_R")):
        return True
    names = {n for sigs in signals.values() for n, _, _ in sigs}
    return any(n.startswith(("R_bank", "S_AXI_HP1")) for n in names)


def flags_line(flags):
    return "@%x" % flags


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mode", choices=["binocular", "monocular"])
    ap.add_argument("--zoom-ms", type=float, default=18.0)
    ap.add_argument("trace")
    ap.add_argument("out")
    a = ap.parse_args()
    signals = read_signals(a.trace)
    mode = a.mode or ("binocular" if binocular(signals) else "monocular")
    # GTKWave shows 2^-zoom time units (ps here) per 200 pixels.
    zoom = -math.log2(a.zoom_ms * 1e9 / WAVE_PX * 200)
    out = [f"[*] BinoFeat SoC ({mode}): signals grouped by block, codes named by traces/filters/",
           f"[*] opens on the trace's first {a.zoom_ms:g} ms; made by traces/make_gtkw.py "
           "(docs/tracing.md)",
           '[dumpfile] "trace.vcd"', f'[savefile] "traces/{os.path.basename(a.out)}"', "[timestart] 0",
           f"[size] {WIDTH} {HEIGHT}", f"[sst_width] {SST}", f"[signals_width] {SIGNALS}",
           "*%.6f -1" % zoom + " -1" * 26]
    for block in ORDER + sorted(set(signals) - set(ORDER)):
        if block not in signals:
            continue
        out += [flags_line(BLANK), "-" + TITLES.get(block, block)]
        for name, full, width in signals[block]:
            filt = next((f for b, pat, f in FILTERS if b == block and re.fullmatch(pat, name)), None)
            if filt:
                out += [flags_line(RJUSTIFY | DEC | FTRANSLATED),
                        "^1 " + FILTER_DIR + filt.format(mode=mode)]
            else:
                out.append(flags_line(RJUSTIFY | (BIN if width == 1 else DEC)))
            out.append(full)
    with open(a.out, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
