#!/usr/bin/env python3
"""Runs two builds of binofeat-sim over the regimes the model knows and says whether every output
is the same, byte for byte: features.csv, matches.csv, ethernet.pcap, trace.vcd and stats.json's
figures (all of stats.json but the host's timings and the parameter names). For a change that
must not move anything (a restructure, a speed-up): docs/architecture.md, "Changing the house".
A parameter only AFTER_SIM has is no difference where a run's config.cfg gives it the default
AFTER_SIM lists (--list-params): a new knob left where the earlier design was; the last lines
name such parameters.

usage: scripts/same_outputs.py BEFORE_SIM AFTER_SIM [--work DIR] [--only NAME,...] [--list]

BEFORE_SIM and AFTER_SIM are binofeat-sim programs (each with its libbinofeat_media.so beside
it). Exit 0 when every regime gives the same outputs, 1 when one differs (each difference is
named), 2 on bad usage.
"""
import argparse
import filecmp
import json
import os
import shutil
import subprocess
import sys

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(SOURCE, "traces"))
import vcd  # noqa: E402  traces/vcd.py
DATA = "/usr/share/doc/opencv-doc/examples/data"
CALIB = f"--set rect.calib={SOURCE}/configs/opencv_stereo_calib.yml"
PAPER = f"--config {SOURCE}/configs/paper.cfg"
SMALL = "--set soc.width=160 --set soc.height=120"


def pairs(first, last):
    left = " ".join(f"{DATA}/left{i:02d}.jpg" for i in range(first, last + 1))
    right = " ".join(f"{DATA}/right{i:02d}.jpg" for i in range(first, last + 1))
    return f"--left {left} --right {right}"


# name -> arguments. Each regime is one reason the frame rate is what it is, or one input kind.
REGIMES = {
    "paper": f"{PAPER} --frames 8",
    "paper_mono": f"--config {SOURCE}/configs/paper_mono.cfg --frames 8",
    "camera_bound": f"--config {SOURCE}/configs/dvp60.cfg --frames 6",
    "small_vcd": f"--config {SOURCE}/configs/small.cfg --frames 4 --vcd",
    "ethernet_bound": f"{PAPER} --set eth.rate_mbps=10 --set algo.threshold=5 --frames 8",
    "arm_bound": f"{PAPER} --set arm.per_result_cycles=10000 --frames 8",
    "matcher_bound": f"{PAPER} --set me.cores=1 --set algo.threshold=5 --frames 6",
    "ddr_bound_ideal": f"{SMALL} --set ddr.model=ideal --set ddr.bytes_per_cycle=0.3 "
                       "--set capture.fifo_lines=240 --frames 6",
    "ddr_bound_ddr3": f"{PAPER} --set ddr.beat_bytes=1 --frames 6",
    "unsustainable": f"{PAPER} --set ddr.model=ideal --set ddr.bytes_per_cycle=1",
    "ring_small": f"{pairs(1, 3)} --set dma.ring_bytes=1024 --set arm.per_result_cycles=10000",
    "free_running": f"{PAPER} --frames 12 --set camera.mode=free_running --set camera.pclk_mhz=60 "
                    "--set frame_buffers.banks=3 --set frame_buffers.policy=overwrite_oldest",
    "no_overlap": "--frames 6 --set soc.width=64 --set soc.height=64 "
                  "--set camera.overlapped_exposure=false --vcd",
    "two_extractors": f"{PAPER} --frames 8 --set fe.count=2",
    "two_extractors_files": f"{PAPER} {pairs(1, 3)} --set fe.count=2",
    "files_calib_lut_ddr": f"{pairs(1, 4)} {CALIB} --vcd",
    "files_calib_lut_bram": f"{pairs(5, 7)} {CALIB} --set rect.map=lut_bram",
    "files_ratio": f"{pairs(1, 3)} --set algo.ratio_percent=80",
    "files_left_right": f"{pairs(1, 3)} --set algo.left_right=true",
    "float_datapath": f"{SMALL} --frames 4 --set algo.datapath=float",
    "monocular_images": f"--image {DATA}/left01.jpg {DATA}/left02.jpg --set soc.mode=monocular",
    "video": f"--frames 3 --video {DATA}/vtest.avi --set soc.width=768 --set soc.height=576",
    "check_mode": f"{SMALL} --frames 4 --set soc.check_mode=true --vcd",
    "check_mode_matcher": f"{SMALL} --frames 4 --set soc.check_mode=true --set me.cores=1 "
                          "--set algo.threshold=20",
    "check_mode_calib": f"--frames 4 --set soc.check_mode=true --set camera.pclk_mhz=24 "
                        f"--set ddr.model=ideal --set ddr.bytes_per_cycle=0.6 {CALIB}",
    "check_mode_mono": f"{SMALL} --frames 4 --set soc.check_mode=true --set soc.mode=monocular",
    "vcd_window": f"{PAPER} --frames 6 --vcd --vcd-frames 2:3",
}

# Written by the host, not the model: how fast the simulation ran, and (in "config") the
# parameters under the names of the build's vocabulary, compared through config.cfg instead.
HOST_KEYS = ("simulator", "config")
ALIASES = {"me.tx_fifo_depth": "tx_fifo.depth", "rect.": "rectifier.", "fe.": "feature_extractor.", "me.": "match_executor.",
           "eth.": "ethernet."}


def full_name(key):
    for short, full in ALIASES.items():
        if key == short or (short.endswith(".") and key.startswith(short)):
            return full + key[len(short):]
    return key


def config_lines(path):
    out = {}
    for line in open(path, encoding="utf-8"):
        line = line.split("#", 1)[0].strip()
        if "=" in line:
            key, value = (s.strip() for s in line.split("=", 1))
            out[full_name(key)] = value
    return out


def short_name(key):
    for short, full in ALIASES.items():
        if key == full or (full.endswith(".") and key.startswith(full)):
            return short + key[len(full):]
    return key


def portable_config(path, work):
    """A copy of config file `path` that both builds read: the short (alias) names, which
    builds before the blocks' names took them understand and later ones still do, and file
    names made absolute (a relative one is relative to the file that names it)."""
    copy = os.path.join(work, "configs", os.path.basename(path))
    os.makedirs(os.path.dirname(copy), exist_ok=True)
    lines = []
    for line in open(path, encoding="utf-8"):
        body = line.split("#", 1)[0]
        if "=" in body:
            key, value = (s.strip() for s in body.split("=", 1))
            if key.endswith((".calib", ".timing")) and value and not value.startswith("/"):
                value = os.path.join(os.path.dirname(os.path.abspath(path)), value)
            line = f"{short_name(key)} = {value}\n"
        lines.append(line)
    with open(copy, "w", encoding="utf-8") as f:
        f.writelines(lines)
    return copy


def run(sim, name, args, work):
    out = os.path.join(work, name)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(work, exist_ok=True)
    words = args.split()
    for i in range(1, len(words)):
        if words[i - 1] == "--config":
            words[i] = portable_config(words[i], work)
    cmd = [sim, "--quiet", "--threads", "2", "--out", out] + words
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    return done.returncode, out, (done.stderr.strip().splitlines() or [""])[-1]


def vcd_values(path):
    """A VCD as its signals (id -> scope.name) and, per timestamp, each changed signal's value at
    the end of that instant (the last change written for it there wins, as a viewer shows it)."""
    trace, values = vcd.read(path), {}
    for at, sid, value in trace.changes:
        values.setdefault(at, {})[sid] = value
    return {sid: trace.full_name(sid) for sid in trace.signals}, values


def vcd_difference(pa, pb):
    """What differs between two VCDs that are not byte for byte the same: the same signals with
    the same value at the end of every instant ("the same changes, in another order within an
    instant"), or the signals whose values differ."""
    na, va = vcd_values(pa)
    nb, vb = vcd_values(pb)
    if na != nb:
        return "trace.vcd: the signals differ"
    moved = {}
    for t in set(va) | set(vb):
        a, b = va.get(t, {}), vb.get(t, {})
        for sid in set(a) | set(b):
            if a.get(sid) != b.get(sid):
                moved[na[sid]] = moved.get(na[sid], 0) + 1
    if not moved:
        return "trace.vcd differs only in the order of changes within an instant"
    return "trace.vcd differs: " + ", ".join(f"{n} at {c} instants" for n, c in sorted(moved.items()))


def list_defaults(sim):
    """The default of every parameter `sim --list-params` lists (name -> value text)."""
    done = subprocess.run([sim, "--list-params"], capture_output=True, text=True, check=False)
    return {w[0]: w[1] for w in (l.split() for l in done.stdout.splitlines()) if len(w) >= 2}


def differences(a, b, new_defaults, new_seen):
    found = []
    names = sorted(set(os.listdir(a)) | set(os.listdir(b)))
    for f in names:
        pa, pb = os.path.join(a, f), os.path.join(b, f)
        if f.endswith("_schema.json"):
            continue  # stats_schema.json describes the figures, it measures nothing
        if not (os.path.exists(pa) and os.path.exists(pb)):
            found.append(f"{f}: only in {'before' if os.path.exists(pa) else 'after'}")
        elif f == "stats.json":
            ja, jb = (json.load(open(p, encoding="utf-8")) for p in (pa, pb))
            for k in HOST_KEYS:
                ja.pop(k, None)
                jb.pop(k, None)
            for k in sorted(set(ja) | set(jb)):
                if ja.get(k) != jb.get(k):
                    found.append(f"stats.json: '{k}' differs")
        elif f == "config.cfg":
            ca, cb = config_lines(pa), config_lines(pb)
            added = {k for k in set(cb) - set(ca) if new_defaults.get(k) == cb[k]}
            new_seen.update(added)
            if ca != {k: v for k, v in cb.items() if k not in added}:
                found.append("config.cfg: the parameters differ")
        elif f.endswith(".vcd") and not filecmp.cmp(pa, pb, shallow=False):
            found.append(vcd_difference(pa, pb))
        elif not filecmp.cmp(pa, pb, shallow=False):
            found.append(f"{f} differs")
    return found


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("before")
    p.add_argument("after")
    p.add_argument("--work", default="same_outputs")
    p.add_argument("--only", default="")
    p.add_argument("--list", action="store_true")
    a = p.parse_args()
    if a.list:
        for name, args in REGIMES.items():
            print(f"{name}: {args}")
        return 0
    only = [n for n in a.only.split(",") if n]
    unknown = [n for n in only if n not in REGIMES]
    if unknown:
        print(f"same_outputs: no regime named {', '.join(unknown)} (--list)", file=sys.stderr)
        return 2
    for sim in (a.before, a.after):
        if not os.access(sim, os.X_OK):
            print(f"same_outputs: '{sim}' is not an executable binofeat-sim", file=sys.stderr)
            return 2
    bad = 0
    new_defaults, new_seen = list_defaults(os.path.abspath(a.after)), set()
    for name, args in REGIMES.items():
        if only and name not in only:
            continue
        rc_a, out_a, err_a = run(os.path.abspath(a.before), name, args,
                                 os.path.join(a.work, "before"))
        rc_b, out_b, err_b = run(os.path.abspath(a.after), name, args,
                                 os.path.join(a.work, "after"))
        found = [] if rc_a == rc_b else [f"exit {rc_a} before, {rc_b} after"]
        # A regime is a run: one that fails as bad input tests nothing.
        for side, rc, err in (("before", rc_a, err_a), ("after", rc_b, err_b)):
            if rc not in (0, 3):
                found.append(f"{side} exited {rc}: {err}")
        if rc_a == rc_b and os.path.isdir(out_a) and os.path.isdir(out_b):
            found += differences(out_a, out_b, new_defaults, new_seen)
        elif rc_a == rc_b and os.path.isdir(out_a) != os.path.isdir(out_b):
            found.append("an output folder on one side only")
        status = "same" if not found else "DIFFERENT: " + "; ".join(found)
        print(f"{name:24s} exit {rc_b}  {status}", flush=True)
        bad += bool(found)
    if new_seen:
        print("parameters only the after build has, at its defaults: " + ", ".join(
            f"{k} = {new_defaults[k]}" for k in sorted(new_seen)))
    print(f"{bad} of {len(only) or len(REGIMES)} regimes differ" if bad else "every output is the same")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
