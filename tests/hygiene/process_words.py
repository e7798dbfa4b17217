#!/usr/bin/env python3
"""Fails on words about how the repository was made rather than what the product is.

    process_words.py ROOT                  every file `git ls-files` lists under ROOT (binary files skipped)
    process_words.py ROOT --files F...     only the files F (relative to ROOT), for the fixture test

Prints one line per hit, `path:line: matched text`, and exits 1 when there is any, 0 when there is none, 77
(skipped) when ROOT is not a git checkout. Matching is case-insensitive, on every line of the file (code, comments,
strings alike). The rules:

- a numbered work round: "session" or "sessions" followed by an integer ("session 6", "sessions 5-6",
  "(session 11)", "since session 12"). The product's own maintenance session keeps its name: "arreg-session",
  "session.jsonl", "a session of 1200 frames", "the session's hits" pass, and so does a decimal after it, a
  measurement of that session ("over the whole session 64.7 us").
- a tracker reference: "issue(s) #N", "issue N" ("issue 3", "(issue 5, item 3)"), "issues N and M". The verb
  passes: "the link issues 100 reads" (plural "issues" with one number), "issue 2 commands" (a plural noun after).
- the budget exception words: waive, waived, waiver, waivers, waiving.
- the checkout words: "worktree(s)" / "work tree(s)", "development machine", "dev machine/box".
- a numbered or named round of work: "round N", "rounds N-M", "round(s) of work/changes/fixes/review",
  "this/last/previous/next/earlier round". Rounding ("round(x)", "rounds to nearest", "rounded up") passes.
- "branch" in the git sense only: "git branch", a kind of git branch ("feature/topic/release/main/master/dev/
  development/remote/upstream branch", "my/our/your/their/own/separate branch"), "on the X branch" / "on this
  branch" (unless X is a CPU word: taken, conditional, loop, ...), a named branch ("branch main", "branch master",
  a quoted or slashed name, "branch X's"), "branch X adds/has/merges ...", "branched off". A CPU or algorithm
  branch passes: "branch-free", "no branch on the data", "a branch per word", "mispredicted branches", "branch
  history", "the taken branch", "every branch of the tile rules".

Not scanned: this script and tests/hygiene/fixtures/ (which hold hits on purpose for the fixture test).
"""
import os
import re
import subprocess
import sys

EXCLUDED_PREFIXES = ("tests/hygiene/fixtures/",)
EXCLUDED_FILES = ("tests/hygiene/process_words.py",)

# A word that may end a CPU- or algorithm-sense "X branch": "on the taken branch" is not a git branch.
_CPU = r"(?:taken|not-taken|untaken|conditional|unconditional|indirect|direct|loop|predicted|mispredicted|hot|cold|" \
       r"likely|unlikely|fast|slow|else|if|equal-fit|busy|other|second|first|same)"
_NOT_WORD = r"(?<![\w./-])"

RULES = [
    re.compile(_NOT_WORD + r"sessions?\s*#?\d+(?:\s*[-–]\s*\d+)?\b(?![.,]\d)", re.I),
    re.compile(_NOT_WORD + r"issues?\s*#\s*\d+", re.I),
    re.compile(_NOT_WORD + r"issue\s+\d+\b(?![.,]\d)(?!\s+[a-z]+s\b)", re.I),
    re.compile(_NOT_WORD + r"issues\s+\d+\s*(?:,|and|-|–)\s*\d+", re.I),
    re.compile(r"\bwaiv(?:e|es|ed|er|ers|ing)\b", re.I),
    re.compile(r"\bwork[ -]?trees?\b", re.I),
    re.compile(r"\b(?:development|dev)[ -](?:machine|box|laptop)s?\b", re.I),
    re.compile(r"\brounds?\s+\d+(?:\s*[-–]\s*\d+)?\b", re.I),
    re.compile(r"\brounds?\s+of\s+(?:work|changes|fixes|review|edits)\b", re.I),
    re.compile(r"\b(?:this|last|previous|next|earlier|later|current)\s+rounds?\b", re.I),
    # git-sense "branch"
    re.compile(r"\bgit\s+(?:-\S+\s+)*branch(?:es)?\b", re.I),
    re.compile(r"\b(?:feature|topic|release|main|master|dev|development|remote|upstream|my|our|your|their|own|"
               r"separate)[ -]branch(?:es)?\b", re.I),
    re.compile(r"\bon\s+(?:the\s+|a\s+|this\s+|that\s+|my\s+|our\s+|your\s+|another\s+|its\s+own\s+)?"
               r"(?:(?!" + _CPU + r"\b)[\w./-]+\s+)?branch(?:es)?\b(?!-)", re.I),
    re.compile(r"\bbranch(?:es)?\s+(?:main|master|`[^`]+`|'[^']+'|\"[^\"]+\"|[\w.-]+/[\w./-]+)", re.I),
    re.compile(r"\bbranch\s+[\w.-]+\s+(?:adds|added|has|had|merges|merged|brings|brought|lands|landed)\b", re.I),
    re.compile(r"\bbranch\s+[\w.-]+'s\b", re.I),
    re.compile(r"\bbranched\s+off\b", re.I),
]


def tracked_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True, capture_output=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    return [p for p in out.decode("utf-8", "surrogateescape").split("\0") if p]


def is_binary(data):
    return b"\0" in data[:8192]


def hits(root, rel):
    try:
        with open(os.path.join(root, rel), "rb") as f:
            data = f.read()
    except OSError as e:
        return [f"{rel}:0: cannot read ({e.strerror})"]
    if is_binary(data):
        return []
    found = []
    for number, line in enumerate(data.decode("utf-8", "replace").splitlines(), 1):
        spans = []
        for rule in RULES:
            for m in rule.finditer(line):
                if not any(s <= m.start() < e for s, e in spans):  # one report per place, whichever rule
                    spans.append((m.start(), m.end()))
        for s, e in sorted(spans):
            found.append(f"{rel}:{number}: {line[s:e].strip()}")
    return found


def main(argv):
    if len(argv) < 2 or argv[1].startswith("-"):
        print(__doc__.strip().splitlines()[0], file=sys.stderr)
        print("usage: process_words.py ROOT [--files F...]", file=sys.stderr)
        return 2
    root = argv[1]
    if len(argv) > 2:
        if argv[2] != "--files":
            print(f"unknown argument {argv[2]}", file=sys.stderr)
            return 2
        files = argv[3:]
    else:
        files = tracked_files(root)
        if files is None:
            print(f"{root}: not a git checkout, nothing to scan (skipped)")
            return 77
        files = [p for p in files if not p.startswith(EXCLUDED_PREFIXES) and p not in EXCLUDED_FILES]
    found = []
    for rel in files:
        found += hits(root, rel)
    for line in found:
        print(line)
    if found:
        print(f"{len(found)} process words: the repository describes the product; the history goes to git",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
