#!/usr/bin/env python3
"""Fails on repository paths named in comments that do not exist.

    comment_paths.py ROOT                  the files `git ls-files` lists under ROOT
    comment_paths.py ROOT --files F...     only the files F (relative to ROOT), which are then the whole tree

Prints one line per stale path, `path:line: token`, and exits 1 when there is any, 0 when there is none, 77
(skipped) when ROOT is not a git checkout.

Where it looks: the comments of C and C++ files (`//`, `///`, `/* */`; string and character literals skipped),
and the `#` comments of CMake, shell and Python files, files starting with `#!`, and systemd units (Python
docstrings count as comments). Not README.md, docs/ or other text: those are checked by reading.

What counts as a path: a token of letters, digits and `_ . + -` with at least one `/`, whose first folder is a
top-level folder of the tree (firmware/, hal/, tests/, ...), a module's include prefix (core/, vision/, hal/, any
name X with some `*/include/X/` in the tree), or a subfolder of the commenting file's folder; and which either has
an extension on its last part (`.cpp`, `.json`, ...) or ends in `/`, or is a bare folder path under a top-level
folder (`hal/linux`, `tests/timing`). A token that runs into `*`, `<`, `{` or `$` (a glob or a placeholder) is
checked up to its last `/`. URLs, absolute paths, and paths under build/ and out/ (build products) are not checked.

A token exists when it is a tracked file or a folder holding one, relative to the repository root, to the
commenting file's folder, or to any `*/include/` folder (the include style, `vision/labelling.hpp`).

Not scanned: tests/hygiene/fixtures/ (which name missing paths on purpose for the fixture test).
"""
import os
import posixpath
import re
import subprocess
import sys

EXCLUDED_PREFIXES = ("tests/hygiene/fixtures/",)
SKIPPED_TOP = ("build", "out")

C_EXTENSIONS = (".c", ".cc", ".cpp", ".cxx", ".h", ".hh", ".hpp")
HASH_EXTENSIONS = (".cmake", ".sh", ".bash", ".py", ".service")

TOKEN = re.compile(r"(?<![\w./~$:@%-])((?:\.\.?/)*[\w+-][\w.+-]*(?:/[\w.+-]+)*/?)")
URL = re.compile(r"\b[a-z][a-z0-9+.-]*://\S*", re.I)
EXTENSION = re.compile(r"\.[A-Za-z][A-Za-z0-9]{0,5}$")
PLACEHOLDER = "*<{$"


def tracked_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True, capture_output=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    return [p for p in out.decode("utf-8", "surrogateescape").split("\0") if p]


def language(rel, text):
    name = posixpath.basename(rel)
    if name.endswith(C_EXTENSIONS):
        return "c"
    if name == "CMakeLists.txt" or name.endswith(HASH_EXTENSIONS):
        return "py" if name.endswith(".py") else "hash"
    if text.startswith("#!"):
        return "py" if "python" in text.split("\n", 1)[0] else "hash"
    return None


def c_comments(text):
    """(line, text) of every comment of a C/C++ source, skipping string, raw-string and character literals."""
    out, i, n, line = [], 0, len(text), 1
    while i < n:
        ch = text[i]
        if ch == "\n":
            line += 1
            i += 1
        elif text.startswith("//", i):
            end = text.find("\n", i)
            end = n if end < 0 else end
            out.append((line, text[i + 2:end]))
            i = end
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end
            for k, part in enumerate(text[i + 2:end].split("\n")):
                out.append((line + k, part))
            line += text.count("\n", i, end)
            i = end + 2
        elif ch == '"' and i > 0 and text[i - 1] == "R" and (i < 2 or not (text[i - 2].isalnum() or text[i - 2] == "_")
                                                            or text[i - 2] in "8uUL"):
            open_paren = text.find("(", i)
            delim = ")" + text[i + 1:open_paren] + '"'
            end = text.find(delim, open_paren)
            end = n if end < 0 else end + len(delim)
            line += text.count("\n", i, end)
            i = end
        elif ch == '"' or (ch == "'" and not (i > 0 and (text[i - 1].isalnum() or text[i - 1] == "_"))):
            # a string or a character literal (a ' after a digit or letter is a digit separator: 1'000)
            j = i + 1
            while j < n and text[j] != ch and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            i = j + 1
        else:
            i += 1
    return out


def hash_comments(text, python):
    """(line, text) of every # comment (and, for Python, every triple-quoted string) outside quotes."""
    out, i, n, line = [], 0, len(text), 1
    while i < n:
        ch = text[i]
        if ch == "\n":
            line += 1
            i += 1
        elif python and text.startswith(('"""', "'''"), i):
            q = text[i:i + 3]
            end = text.find(q, i + 3)
            end = n if end < 0 else end
            for k, part in enumerate(text[i + 3:end].split("\n")):
                out.append((line + k, part))
            line += text.count("\n", i, end)
            i = end + 3
        elif ch == "#" and (i == 0 or text[i - 1] in " \t\n(;" or python):
            end = text.find("\n", i)
            end = n if end < 0 else end
            out.append((line, text[i + 1:end]))
            i = end
        elif ch in "\"'" and not (ch == "'" and i > 0 and text[i - 1].isalnum()):  # it's, don't: not a quote
            j = i + 1
            while j < n and text[j] != ch and (python is False or text[j] != "\n"):
                j += 2 if text[j] == "\\" else 1
            line += text.count("\n", i, min(j, n))
            i = j + 1
        elif not python and ch == "$" and text.startswith(("$#", "${#"), i):
            i += 3
        else:
            i += 1
    return out


class Tree:
    def __init__(self, files):
        self.paths = set()
        self.included = set()  # paths relative to some */include/ folder
        for f in files:
            parts = f.split("/")
            for k in range(1, len(parts) + 1):
                self.paths.add("/".join(parts[:k]))
            for k, part in enumerate(parts[:-1]):
                if part == "include":
                    rest = parts[k + 1:]
                    for m in range(1, len(rest) + 1):
                        self.included.add("/".join(rest[:m]))
        self.top = {p for p in self.paths if "/" not in p and any(q.startswith(p + "/") for q in files)}
        self.modules = {p.split("/")[0] for p in self.included if "/" in p}

    def subfolders(self, folder):
        prefix = folder + "/" if folder else ""
        return {p[len(prefix):] for p in self.paths if p.startswith(prefix) and "/" not in p[len(prefix):]}

    def exists(self, token, folder):
        t = token.rstrip("/")
        if posixpath.normpath(t) in self.paths or t in self.included:
            return True
        return bool(folder) and posixpath.normpath(posixpath.join(folder, t)) in self.paths


def candidates(comment):
    comment = URL.sub(" ", comment)
    for m in TOKEN.finditer(comment):
        token = m.group(1).rstrip(".-+")
        after = comment[m.start(1) + len(token):m.start(1) + len(token) + 1]
        if after and after in PLACEHOLDER:
            cut = token.rfind("/")
            token = token[:cut + 1] if cut > 0 else ""
        if "/" in token:
            yield token


def stale(tree, rel, text):
    kind = language(rel, text)
    if kind is None:
        return []
    comments = c_comments(text) if kind == "c" else hash_comments(text, kind == "py")
    folder = posixpath.dirname(rel)
    local = tree.subfolders(folder)
    found = []
    for line, comment in comments:
        for token in candidates(comment):
            parts = [p for p in token.split("/") if p not in ("", ".")]
            first = next((p for p in parts if p != ".."), "")
            if token.startswith("/") or not first or first in SKIPPED_TOP:
                continue
            relative = token.startswith("../") or first in local
            if not (first in tree.top or first in tree.modules or relative):
                continue
            last = parts[-1]
            looks_like_path = token.endswith("/") or EXTENSION.search(last) or (first in tree.top and len(parts) > 1)
            if looks_like_path and not tree.exists(token, folder):
                found.append(f"{rel}:{line}: {token}")
    return found


def main(argv):
    if len(argv) < 2 or argv[1].startswith("-"):
        print("usage: comment_paths.py ROOT [--files F...]", file=sys.stderr)
        return 2
    root = argv[1]
    if len(argv) > 2:
        if argv[2] != "--files":
            print(f"unknown argument {argv[2]}", file=sys.stderr)
            return 2
        files = scanned = argv[3:]
    else:
        files = tracked_files(root)
        if files is None:
            print(f"{root}: not a git checkout, nothing to scan (skipped)")
            return 77
        scanned = [p for p in files if not p.startswith(EXCLUDED_PREFIXES)]
    tree = Tree(files)
    found = []
    for rel in scanned:
        try:
            with open(os.path.join(root, rel), "rb") as f:
                data = f.read()
        except OSError as e:
            found.append(f"{rel}:0: cannot read ({e.strerror})")
            continue
        if b"\0" in data[:8192]:
            continue
        found += stale(tree, rel, data.decode("utf-8", "replace"))
    for line in found:
        print(line)
    if found:
        print(f"{len(found)} paths named in comments do not exist", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
