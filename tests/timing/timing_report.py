#!/usr/bin/env python3
"""Benchmark table of the frame path: per stage and per frame, host microseconds (median of REPEATS native runs of
timing_probe), instructions (callgrind, one run) and the estimated reference-board cycles (instructions x CPI of
tests/timing/budgets.json), next to each stage's budget.

  python3 tests/timing/timing_report.py [--build build/host] [--repeats 200] [SCENARIO ...]

Scenarios are timing_probe's (typical, noise, stripes, dots, rings, windows, recogniser, pose, overlay); the default is all
of them, plus `tracking` (ROI tracking mode, reported as missing until the probe has it). Prints Markdown.
Host microseconds depend on the machine and its load; instruction counts do not.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIOS = ["typical", "noise", "stripes", "dots", "rings", "windows", "recogniser", "pose", "overlay", "tracking", "fusion"]


def stage_of(section):
    frame, rest = section.split(":", 1)
    return frame, rest.split(".", 1)[0]


def native_times(probe, scenario, repeats):
    out = subprocess.run([probe, scenario, str(repeats)], capture_output=True, text=True)
    if out.returncode != 0:
        return None
    times = {}
    for line in out.stdout.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0] == "time":
            key = stage_of(parts[1])
            times[key] = times.get(key, 0.0) + float(parts[2])
    return times


def callgrind_counts(probe, scenario):
    d = tempfile.mkdtemp(prefix="arreg_report_")
    try:
        cmd = ["valgrind", "--tool=callgrind", "--instr-atstart=no", "--callgrind-out-file=" + d + "/cg.out",
               probe, scenario]
        if subprocess.run(cmd, capture_output=True, text=True).returncode != 0:
            return None
        counts = {}
        for name in os.listdir(d):
            if not name.startswith("cg.out."):
                continue
            text = open(os.path.join(d, name)).read()
            trig = re.search(r"^desc: Trigger: Client Request: (\S+)$", text, re.M)
            summ = re.search(r"^summary: (\d+)$", text, re.M)
            if trig and summ and ":" in trig.group(1):
                key = stage_of(trig.group(1))
                counts[key] = counts.get(key, 0) + int(summ.group(1))
        return counts
    finally:
        shutil.rmtree(d, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build/host")
    ap.add_argument("--repeats", type=int, default=200)
    ap.add_argument("scenarios", nargs="*", default=SCENARIOS)
    args = ap.parse_args()
    probe = os.path.join(args.build, "bin", "timing_probe")
    budgets = json.load(open(os.path.join(HERE, "budgets.json")))
    cpi, hz = budgets["reference"]["cpi"], budgets["reference"]["clock_hz"]
    stage_budget = {k: v["instructions"] for k, v in budgets["stages"].items()}
    for name, group in budgets["groups"].items():  # a group's own budget, else its stages' sum
        stage_budget[name] = group.get("instructions") or sum(stage_budget[s] for s in group["stages"])
    vision = budgets["groups"]["vision"]["stages"]
    print(f"CPI {cpi} at {hz / 1e9:.1f} GHz (estimated board cycles = instructions x CPI); "
          f"host times: median of {args.repeats} runs\n")
    for scenario in args.scenarios:
        times = native_times(probe, scenario, args.repeats)
        counts = callgrind_counts(probe, scenario) if times is not None else None
        print(f"### {scenario}\n")
        if times is None or counts is None:
            print(f"not measured: timing_probe has no scenario '{scenario}' yet"
                  + (" (the ROI tracking mode's scenario)" if scenario == "tracking" else "") + "\n")
            continue
        print("| frame | stage | host us | instructions | est. board cycles | est. board ms | budget (instr) |")
        print("|---|---|---:|---:|---:|---:|---:|")
        frames = sorted({f for f, _ in counts})
        for frame in frames:
            rows = [(s, counts[(f, s)]) for f, s in sorted(counts) if f == frame]
            if frame.startswith("loop."):
                order = ["capture", "front_end", "target", "pose", "track", "overlay", "present"]
                rows.sort(key=lambda r: order.index(r[0]) if r[0] in order else 99)
                rows.append(("vision", sum(c for s, c in rows if s in vision)))
                rows.append(("whole frame", sum(c for s, c in rows if s != "vision")))
            for stage, n in rows:
                us = times.get((frame, stage))
                if stage == "vision":
                    us = sum(times.get((frame, s), 0.0) for s in vision)
                if stage == "whole frame":
                    us = sum(t for (f, s), t in times.items() if f == frame)
                budget = stage_budget.get(stage)
                flag = "" if budget is None or n <= budget else " **over**"
                shown = "-" if us is None else f"{us:.1f}"  # counted but not timed natively (a probe mismatch)
                print(f"| {frame} | {stage} | {shown} | {n:,} | {n * cpi:,.0f} | {n * cpi / hz * 1e3:.2f} | "
                      f"{'' if budget is None else f'{budget:,.0f}'}{flag} |")
        print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
