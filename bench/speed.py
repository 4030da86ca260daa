#!/usr/bin/python3
"""How fast the simulator and the reference tool run, against their goals, in one run
(docs/benchmarks.md). Every program runs as a whole process, start-up and files included.

usage: bench/speed.py [--build DIR] [--baseline DIR] [--reps N] [--only CASE,...] [--json FILE]

--build DIR     the build folder measured (default: build)
--baseline DIR  another build folder (or a folder with its binofeat-sim, libbinofeat_media.so and
                binofeat-ref), run in turn with the measured one: each figure gets its ratio
--reps N        repetitions of every run (default 5); the medians are reported
--only CASES    some of: binocular, monocular, calibrated, video, vcd, scaling, reference,
                explore (default: all)
--json FILE     also write the table as JSON

A simulator's rate is frames per wall second over the frames between a short and a long run of
the same configuration, (long - short) / (t_long - t_short), so start-up cancels; "x silicon" is
that rate over the simulated SoC's own frame rate (stats.json "fps"). The frames never repeat
(the scene with scene.motion_z=0, or a real video), so no figure rests on the memo of repeated
frames. The machine is shared and noisy: compare ratios within one run.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = "/usr/share/doc/opencv-doc/examples/data"
PAPER = ["--config", f"{SOURCE}/configs/paper.cfg"]
NEVER_REPEATING = ["--set", "scene.motion_z=0"]
CALIB = ["--set", f"rectifier.calib={SOURCE}/configs/opencv_stereo_calib.yml"]
PAIRS = [1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14]  # opencv-doc's stereo pairs (26 images)
SCALING = ((640, 480, 220), (1280, 720, 100), (1920, 1080, 60))  # width, height, long run


def scaling_case(name):
    """The arguments and frames (short, long) of a scaling case "scaling_WxH": the paper preset
    at that size, with 11-bit record coordinates above 1024 pixels."""
    w, h = (int(v) for v in name.split("_")[1].split("x"))
    args = PAPER + NEVER_REPEATING + ["--set", f"soc.width={w}", "--set", f"soc.height={h}"]
    if max(w, h) > 1024:
        args += ["--set", "soc.coordinate_bits=11"]
    return args, 20, next(f for sw, sh, f in SCALING if (sw, sh) == (w, h))


CASES = ("binocular", "monocular", "calibrated", "video", "vcd", "scaling", "reference",
         "explore")


def run(cmd, out=None):
    """Wall seconds and peak resident memory (MB) of one process; exits on failure."""
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.monotonic() - start
    err = proc.stderr.read().decode(errors="replace").strip()
    proc.stderr.close()
    if os.waitstatus_to_exitcode(status) not in (0, 3):
        sys.exit(f"speed.py: failed ({err.splitlines()[-1] if err else status}): {' '.join(cmd)}")
    stats = None
    if out and os.path.exists(os.path.join(out, "stats.json")):
        with open(os.path.join(out, "stats.json"), encoding="utf-8") as f:
            stats = json.load(f)
    return wall, usage.ru_maxrss / 1024.0, stats


class Build:
    def __init__(self, folder, work, name):
        self.folder, self.name = os.path.abspath(folder), name
        self.work = os.path.join(work, name)
        os.makedirs(self.work, exist_ok=True)
        for program in ("binofeat-sim", "binofeat-ref"):
            if not os.access(os.path.join(self.folder, program), os.X_OK):
                sys.exit(f"speed.py: no {program} in '{folder}'")

    def program(self, name):
        return os.path.join(self.folder, name)

    def sim(self, args, frames, extra=()):
        out = os.path.join(self.work, "sim")
        shutil.rmtree(out, ignore_errors=True)
        return run([self.program("binofeat-sim"), "--quiet", "--out", out, "--frames",
                    str(frames)] + list(args) + list(extra), out)


def rate(build, args, short, long, samples):
    """Appends (t_short, t_long, fps of the SoC, peak memory of the long run)."""
    t_short = build.sim(args, short)[0]
    t_long, rss_long, stats = build.sim(args, long)
    samples.append((t_short, t_long, stats["fps"] if stats else 0.0, rss_long))


def summarise_rate(samples, short, long):
    t_short = statistics.median(s[0] for s in samples)
    t_long = statistics.median(s[1] for s in samples)
    fps = (long - short) / (t_long - t_short) if t_long > t_short else float("inf")
    silicon = statistics.median(s[2] for s in samples)
    return {"frames_per_second": fps, "soc_fps": silicon,
            "x_silicon": fps / silicon if silicon else 0.0,
            "rss_mb": statistics.median(s[3] for s in samples)}


def simulator_cases(builds, only, reps):
    """Per case and build: the rate summary. The builds take turns, repetition by repetition."""
    cases = {
        "binocular": (PAPER + NEVER_REPEATING, 20, 220),
        "monocular": (["--config", f"{SOURCE}/configs/paper_mono.cfg"] + NEVER_REPEATING, 20, 420),
        "calibrated": (PAPER + NEVER_REPEATING + CALIB, 20, 120),
        "video": (["--video", f"{DATA}/vtest.avi", "--set", "soc.width=768", "--set",
                   "soc.height=576"], 20, 220),
    }
    if "scaling" in only:
        for w, h, _ in SCALING:
            cases[f"scaling_{w}x{h}"] = scaling_case(f"scaling_{w}x{h}")
    chosen = {k: v for k, v in cases.items() if k in only or k.startswith("scaling_")}
    samples = {(k, b.name): [] for k in chosen for b in builds}
    for _ in range(reps):
        for name, (args, short, long) in chosen.items():
            for b in builds:
                if name.startswith("scaling_") and b is not builds[0]:
                    continue  # the scaling is the measured build's own
                rate(b, list(args), short, long, samples[(name, b.name)])
    return {(k, b): summarise_rate(s, chosen[k][1], chosen[k][2])
            for (k, b), s in samples.items() if s}


def vcd_case(builds, reps, frames=120):
    t = {(b.name, v): [] for b in builds for v in (False, True)}
    for _ in range(reps):
        for b in builds:
            for v in (False, True):
                t[(b.name, v)].append(
                    b.sim(PAPER + NEVER_REPEATING, frames, ["--vcd"] if v else [])[0])
    return {b.name: statistics.median(t[(b.name, True)]) / statistics.median(t[(b.name, False)])
            for b in builds}


def reference_case(builds, reps, orb):
    left = [f"{DATA}/left{i:02d}.jpg" for i in PAIRS]
    right = [f"{DATA}/right{i:02d}.jpg" for i in PAIRS]
    times = {b.name: [] for b in builds}
    times["orb"] = []
    for _ in range(reps):
        out = os.path.join(builds[0].work, "orb")
        times["orb"].append(run([orb, "--left"] + left + ["--right"] + right + ["--out", out])[0])
        for b in builds:
            out = os.path.join(b.work, "ref")
            shutil.rmtree(out, ignore_errors=True)
            times[b.name].append(run([b.program("binofeat-ref"), "--left"] + left + ["--right"] +
                                     right + ["--out", out])[0])
    orb_s = statistics.median(times["orb"])
    return orb_s, {b.name: statistics.median(times[b.name]) / orb_s for b in builds}


def explore_case(build, work):
    """Points per minute of a 16-point sweep of the paper preset on this machine's cores:
    local with each point's threads chosen by binofeat-explore, local with every point at
    binofeat-sim's default threads, and through GNU parallel (the local machine as its login)."""
    explore = build.program("binofeat-explore")
    if not os.access(explore, os.X_OK):
        return {}
    sweep = ["--config", f"{SOURCE}/configs/paper.cfg", "--set", "scene.motion_z=0",
             "--sweep", "match_executor.cores=1,2,4,8", "--sweep", "ethernet.rate_mbps=100,1000",
             "--sweep", "algo.threshold=10,20", "--frames", "30", "--no-report"]
    cores = os.cpu_count() or 1
    variants = {"local": [], "local, default threads": ["--sim-args", f"--threads {cores}"]}
    if shutil.which("parallel"):
        logins = os.path.join(work, "sshlogins")
        with open(logins, "w", encoding="utf-8") as f:
            f.write(":\n")  # GNU parallel's name for the local machine (no ssh)
        variants["GNU parallel"] = ["--engine", "parallel", "--sshloginfile", logins]
    result = {}
    for name, extra in variants.items():
        out = os.path.join(work, "sweep")
        shutil.rmtree(out, ignore_errors=True)
        wall = run([explore, "--sim", build.program("binofeat-sim"), "--out", out, "--jobs",
                    str(cores)] + sweep + extra)[0]
        result[name] = 16 / wall * 60
    return result


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--build", default="build")
    p.add_argument("--baseline")
    p.add_argument("--reps", type=int, default=5)
    p.add_argument("--only", default=",".join(CASES))
    p.add_argument("--json")
    a = p.parse_args()
    only = [c for c in a.only.split(",") if c]
    unknown = [c for c in only if c not in CASES]
    if unknown:
        sys.exit(f"speed.py: no case named {', '.join(unknown)} (cases: {', '.join(CASES)})")
    work = tempfile.mkdtemp(prefix="binofeat_speed_")
    builds = [Build(a.build, work, "build")]
    if a.baseline:
        builds.append(Build(a.baseline, work, "baseline"))
    rows = []

    def row(case, figure, value, goal=None, baseline=None, lower_is_better=False):
        met = None
        if goal is not None:
            met = value <= goal if lower_is_better else value >= goal
        rows.append({"case": case, "figure": figure, "value": value, "goal": goal, "met": met,
                     "baseline": baseline,
                     "ratio": value / baseline if baseline else None})

    rates = simulator_cases(builds, only, a.reps)
    goals = {"binocular": 2.0, "monocular": 2.0, "calibrated": 1.0, "video": 2.0}
    for case, goal in goals.items():
        if (case, "build") not in rates:
            continue
        r = rates[(case, "build")]
        base = rates.get((case, "baseline"))
        row(case, "frames per second", r["frames_per_second"], goal * r["soc_fps"],
            base and base["frames_per_second"])
        row(case, "x silicon", r["x_silicon"], goal, base and base["x_silicon"])
    scaling = sorted((k for k, b in rates if k.startswith("scaling_") and b == "build"),
                     key=lambda k: int(k.split("_")[1].split("x")[0]))
    if scaling:
        first = rates[(scaling[0], "build")]
        pixels = lambda k: int(k.split("_")[1].split("x")[0]) * int(k.split("x")[1])
        slopes = {}
        for k in scaling:
            r = rates[(k, "build")]
            per_pixel = r["frames_per_second"] * pixels(k) / (first["frames_per_second"] * 307200)
            row(k, "pixel rate / 640x480's", per_pixel, 0.85)
            row(k, "peak memory, MB", r["rss_mb"])
            if k != scaling[0]:
                slopes[k] = (r["rss_mb"] - first["rss_mb"]) / ((pixels(k) - 307200) / 1e6)
                row(k, "MB per megapixel above 640x480", slopes[k])
            # Flat in frames: the peak of a run of twice the frames (once).
            args, _, frames = scaling_case(k)
            longer = builds[0].sim(args, 2 * frames)[1]
            row(k, "memory, 2x the frames / the frames", longer / r["rss_mb"], 1.1,
                lower_is_better=True)
        if len(slopes) == 2:
            low, high = sorted(slopes.values())
            row("scaling", "memory slopes' ratio (linear: 1)", high / low, 1.15,
                lower_is_better=True)
    if "vcd" in only:
        ratio = vcd_case(builds, a.reps)
        row("vcd", "wall with --vcd / without", ratio["build"], 2.0, ratio.get("baseline"),
            lower_is_better=True)
    if "reference" in only:
        orb = os.path.join(builds[0].folder, "orb_pipeline")
        if os.access(orb, os.X_OK):
            orb_s, ratio = reference_case(builds, a.reps, orb)
            row("reference", "binofeat-ref / ORB pipeline", ratio["build"], 0.5,
                ratio.get("baseline"), lower_is_better=True)
            row("reference", "ORB pipeline seconds", orb_s)
    if "explore" in only:
        for name, ppm in explore_case(builds[0], work).items():
            row("explore", f"points per minute, {name}", ppm)

    print(f"{'case':22s} {'figure':34s} {'value':>10s} {'goal':>10s} {'met':>4s} "
          f"{'baseline':>10s} {'ratio':>7s}")
    for r in rows:
        fmt = lambda v: "" if v is None else f"{v:10.3f}"
        met = "" if r["met"] is None else ("yes" if r["met"] else "NO")
        ratio = "" if r["ratio"] is None else f"{r['ratio']:7.3f}"
        print(f"{r['case']:22s} {r['figure']:34s} {fmt(r['value'])} {fmt(r['goal'])} {met:>4s} "
              f"{fmt(r['baseline'])} {ratio}")
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump(rows, f, indent=1)
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
