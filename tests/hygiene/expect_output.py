#!/usr/bin/env python3
"""Runs a check on a fixture and passes only when it fails the way the fixture says.

    expect_output.py RC EXPECTED -- COMMAND [ARGS...]

Passes (exit 0) when COMMAND exits with RC and its standard output is, line for line, the file EXPECTED; else
prints what differs and exits 1. This is how the hygiene checks show they can fail: each runs on a fixture with
known hits, and a check that reports nothing, or something else, fails the test.
"""
import difflib
import subprocess
import sys


def main(argv):
    if len(argv) < 5 or argv[3] != "--":
        print("usage: expect_output.py RC EXPECTED -- COMMAND [ARGS...]", file=sys.stderr)
        return 2
    rc, expected_path, command = int(argv[1]), argv[2], argv[4:]
    with open(expected_path, encoding="utf-8") as f:
        expected = f.read().splitlines()
    run = subprocess.run(command, capture_output=True, text=True)
    got = run.stdout.splitlines()
    ok = True
    if run.returncode != rc:
        print(f"exit code {run.returncode}, expected {rc}")
        ok = False
    if got != expected:
        print(f"output differs from {expected_path}:")
        sys.stdout.writelines(l + "\n" for l in difflib.unified_diff(expected, got, "expected", "got", lineterm=""))
        ok = False
    if not ok and run.stderr:
        print("stderr:\n" + run.stderr, end="")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
