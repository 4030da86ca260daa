#!/usr/bin/env python3
"""The rules of the house (docs/architecture.md, "The map of the house"), checked by CTest as
check_house: `check_house.py SOURCE_DIR`.

- Every block is one folder models/<block>/ with its module (<block>.hpp), a README.md and its
  own tests (tests/models/<block>/test_*.cpp).
- No block reads another block's configuration: a block's files include no other block's
  <block>_config.hpp and not the SoC's (sc_main/soc_config.hpp). What a block needs from the
  others is passed to it at construction.
- No function in models/ or sc_main/ is longer than 150 lines.
Prints one line per breach and exits 1 if there is any.
"""
import os
import re
import sys

MAX_FUNCTION_LINES = 150
SHARED = "common"  # models/common: what several blocks share


def blocks(models):
    return sorted(d for d in os.listdir(models)
                  if os.path.isdir(os.path.join(models, d)) and d != SHARED)


def sources(folder):
    for root, _, files in os.walk(folder):
        for f in sorted(files):
            if f.endswith((".hpp", ".cpp")):
                yield os.path.join(root, f)


def strip(text):
    """The code without comments and string or character literals (braces in them are not
    braces)."""
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    text = re.sub(r'R"(\w*)\((.*?)\)\1"', lambda m: '""' + "\n" * m.group(0).count("\n"),
                  text, flags=re.S)
    text = re.sub(r'"(\\.|[^"\\\n])*"', '""', text)
    return re.sub(r"'(\\.|[^'\\\n])'", "''", text)


def long_functions(path):
    """(name line, length) of every function body longer than the limit: a brace opened outside
    any other brace but a namespace's, on a line (or after a line) holding a parenthesis."""
    lines = strip(open(path, encoding="utf-8").read()).split("\n")
    out, depth, namespaces, start, head = [], 0, 0, None, ""
    for number, line in enumerate(lines, 1):
        for i, c in enumerate(line):
            if c == "{":
                if depth == namespaces and re.match(r"\s*(inline\s+)?namespace\b", line[:i] or head):
                    namespaces += 1
                elif depth == namespaces and start is None and "(" in (head + line[:i]):
                    start = number
                depth += 1
            elif c == "}":
                depth -= 1
                if depth < namespaces:
                    namespaces = depth
                elif depth == namespaces and start is not None:
                    if number - start + 1 > MAX_FUNCTION_LINES:
                        out.append((start, number - start + 1))
                    start = None
        head = line if line.strip() else head
        if line.rstrip().endswith((";", "}")):
            head = ""
    return out


def main():
    source = sys.argv[1]
    models = os.path.join(source, "models")
    found = []
    names = blocks(models)
    for block in names:
        folder = os.path.join(models, block)
        for needed in (block + ".hpp", "README.md"):
            if not os.path.isfile(os.path.join(folder, needed)):
                found.append(f"models/{block}/: no {needed}")
        tests = os.path.join(source, "tests", "models", block)
        if not (os.path.isdir(tests) and any(f.startswith("test_") for f in os.listdir(tests))):
            found.append(f"models/{block}/: no test of its own in tests/models/{block}/")
        for path in sources(folder):
            for line in open(path, encoding="utf-8"):
                m = re.match(r'\s*#include "(([a-z_]+)/\2_config\.hpp|soc_config\.hpp)"', line)
                if m and m.group(2) != block:
                    found.append(f"{os.path.relpath(path, source)}: reads another block's "
                                 f"configuration ({m.group(1)})")
    for folder in ("models", "sc_main"):
        for path in sources(os.path.join(source, folder)):
            for start, length in long_functions(path):
                found.append(f"{os.path.relpath(path, source)}:{start}: a function of {length} "
                             f"lines (at most {MAX_FUNCTION_LINES})")
    for line in found:
        print(line)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
