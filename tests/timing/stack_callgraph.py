#!/usr/bin/env python3
"""Static bound on the frame path's stack: the deepest chain of direct calls from app::FrameLoop::step (and
FrameLoop::init), summing each function's frame from gcc's call-graph files (-fcallgraph-info=su writes a .ci file
next to each object of firmware/ and hal/, with every function's stack usage and its direct calls; inlined callees
are already part of their caller's frame).

  python3 tests/timing/stack_callgraph.py BUILD_DIR BUDGET_BYTES

Prints the deepest chain with each frame and fails (exit 1) when it exceeds BUDGET_BYTES (times
ARREG_TIMING_BUDGET_SCALE), when a function on the frame path has an unbounded (dynamic) frame, or when the frame
path is recursive. Calls the graph cannot follow are listed: indirect calls (the HAL's virtual devices, whose
backends add their own frames: the measured high-water mark of tests/timing/stack_test.cpp covers the simulated and
replay ones) and calls into libc/libstdc++ (not built with the flag).
"""
import os
import re
import sys

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
BYTES = re.compile(r"\\n(\d+) bytes \(([a-z,]+)\)")
ROOTS = ("arreg::app::FrameLoop::step()", "arreg::app::FrameLoop::init(")


def load(build):
    frames, names, calls, qualifiers = {}, {}, {}, {}
    for top, _, files in os.walk(build):
        if "/firmware/" not in top + "/" and "/hal/" not in top + "/":
            continue
        for f in files:
            if not f.endswith(".ci"):
                continue
            for line in open(os.path.join(top, f), errors="replace"):
                m = NODE.search(line)
                if m:
                    title, label = m.group(1), m.group(2)
                    names.setdefault(title, label.split("\\n")[0])
                    b = BYTES.search(label)
                    if b:  # a definition (an external declaration has no size)
                        frames[title] = max(frames.get(title, 0), int(b.group(1)))
                        qualifiers[title] = b.group(2)
                    continue
                m = EDGE.search(line)
                if m:
                    calls.setdefault(m.group(1), set()).add(m.group(2))
    return frames, names, calls, qualifiers


def deepest(title, frames, calls, memo, stack, problems):
    if title in memo:
        return memo[title]
    if title in stack:
        problems.append("recursion through " + title)
        return 0, [title]
    stack.add(title)
    best, chain = 0, []
    for callee in sorted(calls.get(title, ())):
        if callee in frames:
            depth, sub = deepest(callee, frames, calls, memo, stack, problems)
            if depth > best:
                best, chain = depth, sub
    stack.discard(title)
    memo[title] = (frames.get(title, 0) + best, [title] + chain)
    return memo[title]


def main():
    build, budget = sys.argv[1], float(sys.argv[2]) * float(os.environ.get("ARREG_TIMING_BUDGET_SCALE", "1"))
    frames, names, calls, qualifiers = load(build)
    roots = [t for t, n in names.items() if t in frames and any(r in n for r in ROOTS)]
    if not roots:
        print(f"no call-graph files with FrameLoop::step under {build} (built with -fcallgraph-info=su?)")
        return 1
    status, memo, problems = 0, {}, []
    for root in sorted(roots, key=lambda t: names[t]):
        depth, chain = deepest(root, frames, calls, memo, set(), problems)
        print(f"{names[root]}: deepest direct call chain {depth} bytes (budget {budget:.0f})")
        for t in chain:
            print(f"  {frames[t]:6d}  {qualifiers.get(t, '')[:16]:16s} {names[t][:110]}")
        reach, todo = set(), [root]
        while todo:
            t = todo.pop()
            if t not in reach:
                reach.add(t)
                todo.extend(c for c in calls.get(t, ()) if c in frames)
        dynamic = sorted(names[t] for t in reach if "dynamic" in qualifiers.get(t, "") and
                         "bounded" not in qualifiers.get(t, ""))
        indirect = sum(1 for t in reach if "__indirect_call" in calls.get(t, ()))
        external = sorted({names.get(c, c) for t in reach for c in calls.get(t, ())
                           if c not in frames and c != "__indirect_call"})
        print(f"  not followed: indirect calls from {indirect} functions; {len(external)} external callees "
              f"(libc/libstdc++), e.g. {', '.join(external[:4])}")
        if dynamic:
            print("  unbounded dynamic frames: " + "; ".join(dynamic))
            status = 1
        if depth > budget:
            print(f"  over the budget of {budget:.0f} bytes (memory.stack_bytes of tests/timing/budgets.json)")
            status = 1
    for p in sorted(set(problems)):
        print("  " + p)
        status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
