#!/usr/bin/env python3
"""Checks the numbers the docs quote from the field trial against the committed results.json.

Usage: check_results_text.py [RESULTS_JSON [MARKDOWN...]]
  Defaults: docs/results/results.json (the committed default run, `scripts/results` rewrites it) and the files
  that quote it, README.md, examples/field_trial/README.md, docs/demo.md and docs/decisions.md, from the
  repository root.

A quoted number carries a mark, an HTML comment right after it (invisible once rendered) that names where
results.json holds it:

    <!-- results -->                 opens a results section; <!-- results: fig9 --> opens one whose paths
    ...                              are relative to fig9; <!-- /results --> closes it
    0.86<!--descriptors/cross/mean-->  the value at that path, rounded to the digits written (0.86: 0.855-0.865)
    82<!--fig7_loo/k1/mean %-->      the value is a fraction, the text a percentage (x 100)
    48.4 +- 6.2<!--band/mean+-sd-->  a mean and its sd: the two numbers before it, against band/mean and band/sd
    0.16<!--calibration/t_mm x1000-->  any other factor (m written as mm)
    <!--@table3/rows/object=A-1-->   the base of the marks that follow on the same line (a table row)
    0.019<!--paper-->                the paper's number beside ours, not ours: not checked
    4.3<!--text-->                   not a result (a setting, a version): allowed in a results section

A path is keys and array indices joined by '/', relative to the current base (a leading '/' makes it absolute);
a segment key=value picks the element of an array whose `key` is `value` (rows/object=A-1).

Inside a results section every decimal number and every percentage outside code spans must carry a mark, so a
new number cannot be typed in unchecked; section numbers after Fig., Table, ch., section, Algorithm or thesis, and the
header row of a table (labels such as "[0.7, 0.9)" or "alpha = 0.8"), are not numbers. Marks outside results
sections are checked too. Exit status 1 lists every mismatch and unmarked number.
"""
import json
import os
import re
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
DEFAULT_RESULTS = os.path.join(ROOT, "docs", "results", "results.json")
DEFAULT_TEXTS = [
    os.path.join(ROOT, p) for p in ("README.md", "examples/field_trial/README.md", "docs/demo.md", "docs/decisions.md")
]

RESULTS_OPEN = re.compile(r"<!--\s*results(?::\s*(\S*))?\s*-->")
RESULTS_CLOSE = re.compile(r"<!--\s*/results\s*-->")
COMMENT = re.compile(r"<!--(.*?)-->")
# A number not glued to a word or another number: 12, 0.86, 1,000 is two numbers (never decimals).
NUMBER = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?)(%?)(?![\w])")
REFERENCE = re.compile(r"(?:Fig\.|Figs\.|Table|Tables|ch\.|chapter|section|sections|Algorithm|thesis)\s*$")
SCALE = re.compile(r"^(.*?)\s+(%|x(\d+(?:\.\d+)?))$")
TABLE_RULE = re.compile(r"^\s*\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$")
PAIR = "mean+-sd"  # a mark path ending so checks "MEAN +- SD"
PLUS_MINUS = re.compile(r"^\s*\+-\s*$")


class Problem(Exception):
    pass


def resolve(data, path):
    """The value at `path` (segments joined by '/'; key=value selects an array element)."""
    node = data
    for seg in [s for s in path.split("/") if s]:
        if isinstance(node, list):
            if "=" in seg:
                key, want = seg.split("=", 1)
                hits = [e for e in node if isinstance(e, dict) and str(e.get(key)) == want]
                if len(hits) != 1:
                    raise Problem(f"{len(hits)} elements with {key} = {want}")
                node = hits[0]
            elif seg.isdigit() and int(seg) < len(node):
                node = node[int(seg)]
            else:
                raise Problem(f"no element {seg}")
        elif isinstance(node, dict) and seg in node:
            node = node[seg]
        else:
            raise Problem(f"no key '{seg}'")
    return node


def join(base, path):
    if path.startswith("/"):
        return path
    return f"{base.rstrip('/')}/{path}" if base else path


def expected_text(value, decimals, factor):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise Problem(f"not a number: {value!r}")
    return f"{value * factor:.{decimals}f}"


def mark_path(body):
    """A mark's path and factor: 'p %' is x 100, 'p x1000' x 1000."""
    scaled = SCALE.match(body)
    if not scaled:
        return body, 1.0
    return scaled.group(1), 100.0 if scaled.group(2) == "%" else float(scaled.group(3))


def strip_code(line, in_fence):
    """The line with code spans blanked (same length, so columns stay), and whether a fence is open after it."""
    if line.lstrip().startswith("```"):
        return " " * len(line), not in_fence
    if in_fence:
        return " " * len(line), in_fence
    return re.sub(r"`[^`]*`", lambda m: " " * len(m.group(0)), line), in_fence


def check_text(text, data, name="<text>"):
    """Problems found in one Markdown text, as 'name:line: message' strings, and the number of marks checked."""
    problems, marks = [], 0
    section = None  # the base of the open results section, or None outside one
    base = ""
    in_fence = False
    lines = text.splitlines()
    for lineno, raw in enumerate(lines, 1):
        line, in_fence = strip_code(raw, in_fence)
        where = f"{name}:{lineno}"
        base = section or ""  # an @ base lasts to the end of its line
        header = lineno < len(lines) and TABLE_RULE.match(lines[lineno])
        opened = RESULTS_OPEN.search(line)
        if opened:
            if section is not None:
                problems.append(f"{where}: a results section opens inside another")
            section = opened.group(1) or ""
            base = section
            continue
        if RESULTS_CLOSE.search(line):
            if section is None:
                problems.append(f"{where}: <!-- /results --> without an open section")
            section, base = None, ""
            continue
        pos = 0
        for segment_end, comment in [(m.start(), m) for m in COMMENT.finditer(line)] + [(len(line), None)]:
            segment = line[pos:segment_end]
            numbers = list(NUMBER.finditer(segment))
            body = comment.group(1).strip() if comment is not None else ""
            attached = bool(numbers) and numbers[-1].end() == len(segment) and not body.startswith("@")
            pair = attached and mark_path(body)[0].endswith(PAIR)
            if pair and (len(numbers) < 2 or not PLUS_MINUS.match(segment[numbers[-2].end() : numbers[-1].start()])):
                problems.append(f"{where}: a {PAIR} mark needs 'MEAN +- SD' before it")
                attached = pair = False
            marked = {len(numbers) - 1, len(numbers) - 2} if pair else {len(numbers) - 1} if attached else set()
            for k, n in enumerate(numbers):
                if k in marked:
                    continue  # the numbers the comment marks
                decimal = "." in n.group(1) or n.group(2) == "%"
                if section is not None and decimal and not header and not REFERENCE.search(segment[: n.start()]):
                    problems.append(f"{where}: unmarked number {n.group(0)} in a results section")
            if comment is not None:
                if body.startswith("@"):
                    base = join(section or "", body[1:].strip())
                elif attached and body not in ("paper", "text"):
                    path, factor = mark_path(body)
                    checks = [(numbers[-1], path)]
                    if pair:
                        stem = path[: -len(PAIR)]
                        checks = [(numbers[-2], stem + "mean"), (numbers[-1], stem + "sd")]
                    for number, p in checks:
                        marks += 1
                        written = number.group(1)
                        decimals = len(written.split(".")[1]) if "." in written else 0
                        try:
                            want = expected_text(resolve(data, join(base, p)), decimals, factor)
                            if want != written:
                                problems.append(f"{where}: {written} but results.json {join(base, p)} gives {want}")
                        except Problem as e:
                            problems.append(f"{where}: {written}: {join(base, p)}: {e}")
                pos = comment.end()
            else:
                pos = segment_end
    if section is not None:
        problems.append(f"{name}: a results section is not closed")
    return problems, marks


def main(argv):
    if any(a.startswith("-") for a in argv[1:]):
        print(__doc__, file=sys.stderr)
        return 2
    results = argv[1] if len(argv) > 1 else DEFAULT_RESULTS
    texts = argv[2:] if len(argv) > 2 else DEFAULT_TEXTS
    with open(results, encoding="utf-8") as f:
        data = json.load(f)
    problems, total = [], 0
    for path in texts:
        with open(path, encoding="utf-8") as f:
            found, marks = check_text(f.read(), data, path)
        if marks == 0:
            found.append(f"{path}: no marked number at all (were the marks lost?)")
        problems += found
        total += marks
    for p in problems:
        print(p)
    if problems:
        print(f"check_results_text: {len(problems)} problem(s); fix the text, or regenerate results.json with "
              "scripts/results and update the text with it")
        return 1
    print(f"check_results_text: {total} marked numbers in {len(texts)} files match {results}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
