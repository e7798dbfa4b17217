#!/usr/bin/env python3
"""Cross-checks the documentation against the code (Python 3 standard library only).

  check_docs.py [--repo DIR] [--docs DIR]     check; exit 0 when every check passes, 1 otherwise
  check_docs.py --self-test [--repo DIR]      check wrong copies of the docs; exit 0 when each is rejected

Checks, on README.md and docs/*.md under --docs (default: the repository):
- every number in the tables of docs/timing_budget.md marked `<!-- check_docs: budgets -->`, `work_model` and
  `memory` (up to `<!-- /check_docs -->`) equals tests/timing/budgets.json and the constants of
  firmware/core/include/core/ (limits.hpp, work_model.hpp), and each stage's estimated cycles equal its
  instructions x the file's CPI; the budgets table names every stage and group of budgets.json;
- every repository path in inline backticks (and every path-like word of a backticked command) and every relative
  Markdown link or image exists in the repository; paths under out/ and build/ are outputs and are not checked;
  fenced code blocks are not checked;
- README.md has at most 210 lines.
"""
import argparse
import ast
import glob
import json
import os
import re
import shutil
import sys
import tempfile

README_MAX_LINES = 210
OUTPUT_DIRS = ("out", "build")
MARK = re.compile(r"<!--\s*check_docs:\s*(\w+)\s*-->(.*?)<!--\s*/check_docs\s*-->", re.S)


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


# ---- the firmware's constants ---------------------------------------------------------------------------------
def constants(repo):
    """name -> integer, for the `inline constexpr <type> kName = <expr>;` of the core headers (casts dropped)."""
    exprs = {}
    for path in sorted(glob.glob(os.path.join(repo, "firmware", "core", "include", "core", "*.hpp"))):
        text = re.sub(r"//[^\n]*", "", read(path))
        for m in re.finditer(r"\bconstexpr\s+[\w:]+\s+(k\w+)\s*=\s*([^;{}]+);", text):
            exprs[m.group(1)] = m.group(2)
    values = {}

    def value(name, depth=0):
        if name in values:
            return values[name]
        if name not in exprs or depth > 20:
            raise KeyError(name)
        expr = re.sub(r"\b(?:std::)?u?int\d+_t\s*\(|\bstd::size_t\s*\(|\bsize_t\s*\(", "(", exprs[name])
        values[name] = evaluate(ast.parse(expr.strip(), mode="eval").body, lambda n: value(n, depth + 1))
        return values[name]

    return value


def evaluate(node, lookup):
    if isinstance(node, ast.Constant) and isinstance(node.value, int):
        return node.value
    if isinstance(node, ast.Name):
        return lookup(node.id)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        return -evaluate(node.operand, lookup)
    if isinstance(node, ast.BinOp):
        a, b = evaluate(node.left, lookup), evaluate(node.right, lookup)
        ops = {ast.Add: lambda: a + b, ast.Sub: lambda: a - b, ast.Mult: lambda: a * b, ast.Div: lambda: a // b}
        if type(node.op) in ops:
            return ops[type(node.op)]()
    raise ValueError("not a constant expression")


# ---- marked tables ----------------------------------------------------------------------------------------------
def marked_tables(text):
    """kind -> list of rows, each a list of cell strings (header and separator rows dropped)."""
    tables = {}
    for m in MARK.finditer(text):
        rows = [[c.strip() for c in line.strip().strip("|").split("|")]
                for line in m.group(2).splitlines() if line.strip().startswith("|")]
        tables[m.group(1)] = [r for r in rows[1:] if not all(set(c) <= set("-: ") for c in r)]
    return tables


def number(cell):
    """The integer a cell states ("3 333 333", "1,400,000", "**2.27 M**" is not exact: None)."""
    s = cell.replace("*", "").replace(",", "").replace("\u202f", "").replace("\u00a0", "").replace(" ", "")
    return int(s) if re.fullmatch(r"-?\d+", s) else None


def key(cell):
    m = re.fullmatch(r"`([^`]+)`", cell.strip())
    return m.group(1) if m else None


def check_budgets(docs, repo, fail):
    path = os.path.join(docs, "docs", "timing_budget.md")
    if not os.path.exists(path):
        fail("docs/timing_budget.md is missing")
        return
    tables = marked_tables(read(path))
    budgets = json.loads(read(os.path.join(repo, "tests", "timing", "budgets.json")))
    cpi = budgets["reference"]["cpi"]
    expected = {k: v["instructions"] for k, v in budgets["stages"].items()}
    expected.update({k: v["instructions"] for k, v in budgets["groups"].items()})
    for kind in ("budgets", "work_model", "memory"):
        if kind not in tables:
            fail(f"docs/timing_budget.md: no table marked <!-- check_docs: {kind} -->")
    seen = set()
    for row in tables.get("budgets", []):
        name = key(row[0]) if row else None
        if name is None or len(row) < 3:
            fail(f"docs/timing_budget.md budgets table: row {row!r} has no `stage`, instructions and cycles")
            continue
        seen.add(name)
        inst, cycles = number(row[1]), number(row[2])
        if name not in expected:
            fail(f"docs/timing_budget.md: stage `{name}` is not in tests/timing/budgets.json")
        elif inst != expected[name]:
            fail(f"docs/timing_budget.md: `{name}` budget {row[1]!r}, budgets.json has {expected[name]}")
        if inst is not None and (cycles is None or abs(cycles - inst * cpi) > 1):
            fail(f"docs/timing_budget.md: `{name}` cycles {row[2]!r}, expected {inst} x {cpi} = {inst * cpi:.0f}")
    for name in sorted(set(expected) - seen):
        fail(f"docs/timing_budget.md budgets table: stage `{name}` of budgets.json is missing")
    memory = budgets["memory"]
    for row in tables.get("memory", []):
        name = key(row[0]) if row else None
        if name not in memory:
            fail(f"docs/timing_budget.md memory table: `{name}` is not in budgets.json's memory")
        elif number(row[1]) != memory[name]:
            fail(f"docs/timing_budget.md: `{name}` {row[1]!r}, budgets.json has {memory[name]}")
    value = constants(repo)
    for row in tables.get("work_model", []):
        name = key(row[0]) if row else None
        try:
            actual = value(name)
        except (KeyError, ValueError, SyntaxError):
            fail(f"docs/timing_budget.md work_model table: `{name}` is not a constant of firmware/core")
            continue
        if number(row[1]) != actual:
            fail(f"docs/timing_budget.md: `{name}` {row[1]!r}, firmware/core has {actual}")


# ---- paths ------------------------------------------------------------------------------------------------------
def doc_files(docs):
    files = [os.path.join(docs, "README.md")] + sorted(glob.glob(os.path.join(docs, "docs", "*.md")))
    return [f for f in files if os.path.exists(f)]


def inline_code(text):
    text = re.sub(r"^(```|~~~).*?^\1[^\n]*$", "", text, flags=re.S | re.M)  # fenced blocks
    text = re.sub(r"<!--.*?-->", "", text, flags=re.S)
    return re.findall(r"`([^`\n]+)`", text)


def candidate_paths(span, top_dirs):
    for word in span.split():
        word = word.strip("\"'(),;:").split("=", 1)[-1]
        if "/" not in word or word.startswith(("/", "-", "http")) or re.search(r"[<>{}$\[\]]", word):
            continue
        first = word.split("/", 1)[0]
        if first in top_dirs or first in OUTPUT_DIRS:
            yield word


def link_targets(text):
    """Relative targets of Markdown links and images, `[text](target)`, outside fenced blocks."""
    text = re.sub(r"^(```|~~~).*?^\1[^\n]*$", "", text, flags=re.S | re.M)
    for t in re.findall(r"\]\(([^)\s]+)\)", text):
        if not re.match(r"[a-z]+:|#|/", t):
            yield t.split("#", 1)[0]


def check_paths(docs, repo, fail):
    top_dirs = {d for d in os.listdir(repo) if os.path.isdir(os.path.join(repo, d)) and d != ".git"}
    for path in doc_files(docs):
        name = os.path.relpath(path, docs)
        text = read(path)
        base = os.path.relpath(os.path.dirname(path), docs)
        for t in link_targets(text):  # relative to the document's folder
            if not os.path.exists(os.path.join(repo, base, t)):
                fail(f"{name}: link ({t}) does not exist in the repository")
        for span in inline_code(text):
            for p in candidate_paths(span, top_dirs):
                if p.split("/", 1)[0] in OUTPUT_DIRS:
                    continue
                target = os.path.join(repo, p.rstrip("/"))
                if not (glob.glob(target) if "*" in p else os.path.exists(target)):
                    fail(f"{name}: `{span}`: {p} does not exist in the repository")


def check_readme(docs, fail):
    path = os.path.join(docs, "README.md")
    if not os.path.exists(path):
        fail("README.md is missing")
        return
    n = len(read(path).splitlines())
    if n > README_MAX_LINES:
        fail(f"README.md has {n} lines, more than {README_MAX_LINES}")


def check(docs, repo):
    failures = []
    check_readme(docs, failures.append)
    check_budgets(docs, repo, failures.append)
    check_paths(docs, repo, failures.append)
    return failures


# ---- self-test: each wrong copy must be rejected --------------------------------------------------------------
def wrong_copies(repo):
    """(what, edit) pairs; edit(docs_dir) breaks one thing in a copy of the docs."""
    def budget(d):
        p = os.path.join(d, "docs", "timing_budget.md")
        s = read(p)
        t = re.sub(r"(\| `threshold` \| )270 000", r"\g<1>300 000", s, count=1)
        assert t != s, "the threshold row of the budgets table was not found"
        open(p, "w", encoding="utf-8").write(t)

    def constant(d):
        p = os.path.join(d, "docs", "timing_budget.md")
        s = read(p)
        t = re.sub(r"(\| `kLabellingRefinementPool` \| )[\d ]+", r"\g<1>2 373 333 ", s, count=1)
        assert t != s, "the pool row of the work_model table was not found"
        open(p, "w", encoding="utf-8").write(t)

    def path(d):
        with open(os.path.join(d, "docs", "architecture.md"), "a", encoding="utf-8") as f:
            f.write("\nSee `firmware/vision/include/vision/no_such_stage.hpp`.\n")

    def length(d):
        with open(os.path.join(d, "README.md"), "a", encoding="utf-8") as f:
            f.write("\n" * (README_MAX_LINES + 1))

    return [("a stage budget changed", budget), ("a frame-budget constant changed", constant),
            ("a path that does not exist", path), ("README.md too long", length)]


def self_test(repo):
    ok = True
    base = check(repo, repo)
    if base:
        print("self-test: the docs themselves fail:\n  " + "\n  ".join(base))
        ok = False
    for what, edit in wrong_copies(repo):
        d = tempfile.mkdtemp(prefix="check_docs_")
        try:
            shutil.copy(os.path.join(repo, "README.md"), d)
            shutil.copytree(os.path.join(repo, "docs"), os.path.join(d, "docs"))
            edit(d)
            new = [f for f in check(d, repo) if f not in base]  # rejected for this copy's own fault
            print(f"self-test: {what}: {'rejected' if new else 'NOT REJECTED'}")
            for f in new:
                print("  " + f)
            ok = ok and bool(new)
        finally:
            shutil.rmtree(d)
    return 0 if ok else 1


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--repo", default=os.path.normpath(os.path.join(here, "..", "..")))
    p.add_argument("--docs", help="folder with README.md and docs/ (default: the repository)")
    p.add_argument("--self-test", action="store_true")
    a = p.parse_args()
    if a.self_test:
        return self_test(a.repo)
    failures = check(a.docs or a.repo, a.repo)
    for f in failures:
        print("FAIL " + f)
    print(f"check_docs: {len(failures)} failure(s)" if failures else "check_docs: docs agree with the code")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
