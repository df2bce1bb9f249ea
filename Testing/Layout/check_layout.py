"""The source tree's layout rules, checked: python3 check_layout.py ROOT

- no source file over 600 lines in Filters/ and Rendering/ (their cores included);
- no function over 80 lines in the VTK and ParaView classes (Filters/*.cxx,
  Rendering/*.cxx, Rendering/Representation/), none over 150 in the C cores
  (Filters/Core/, Rendering/Core/);
- every particle array name (vtkPBVRParticleFields.h) spelt as a literal
  there and nowhere else in Filters/ and Rendering/;
- every sampling method's label and number in the core's table alone
  (Filters/Core/pbvr_method.h): no other source or XML file spells a label.

A function is what the project's clang-format style makes of one: a
signature from column 0, its body from a "{" alone at column 0 to the next
"}" alone at column 0. Prints each breach, then "N passed, N failed".
"""
import os
import re
import sys

root = sys.argv[1]
FILE_LINES = 600
SOURCES = (".c", ".h", ".cxx")
failures, passes = [], 0


def sources(folder):
    for d, _, files in os.walk(os.path.join(root, folder)):
        for f in sorted(files):
            if f.endswith(SOURCES) or f.endswith(".xml.in"):
                yield os.path.join(d, f)


def rel(path):
    return os.path.relpath(path, root)


def check(ok, what):
    global passes
    if ok:
        passes += 1
    else:
        failures.append(what)


NOT_FUNCTIONS = re.compile(r"^(namespace|extern|struct|class|enum|typedef|union|static const|const)\b")


def functions(lines):
    """(name, first line, length) of each function body at column 0."""
    i = 0
    while i < len(lines):
        if lines[i].rstrip() != "{":
            i += 1
            continue
        start = i - 1
        while start > 0 and lines[start - 1].strip() and lines[start][:1] in (" ", "\t"):
            start -= 1
        head = lines[start]
        end = i + 1
        while end < len(lines) and lines[end].rstrip() not in ("}", "};"):
            end += 1
        if not NOT_FUNCTIONS.match(head) and "=" not in head.split("(")[0]:
            name = head.split("(")[0].split()[-1] if "(" in head else head.strip()
            yield name, start + 1, end - start + 1
        i = end + 1


def check_sizes():
    for folder in ("Filters", "Rendering"):
        for path in sources(folder):
            with open(path, encoding="utf-8") as f:
                lines = f.read().split("\n")
            check(len(lines) <= FILE_LINES + 1, f"{rel(path)}: {len(lines) - 1} lines (at most {FILE_LINES})")
            if not path.endswith((".c", ".cxx")):
                continue
            core = os.sep + "Core" + os.sep in path
            limit = 150 if core else 80
            for name, first, length in functions(lines):
                check(length <= limit, f"{rel(path)}:{first}: {name} is {length} lines (at most {limit})")


def literals_in(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"^\s*#\s*include[^\n]*", "", text, flags=re.M)
    return re.findall(r'"((?:[^"\\\n]|\\.)*)"', text)


def check_names():
    contract = os.path.join(root, "Filters", "vtkPBVRParticleFields.h")
    names = literals_in(contract)
    check(len(names) >= 20, f"{rel(contract)}: {len(names)} names (expected every particle array's)")
    check(len(set(names)) == len(names), f"{rel(contract)}: a name spelt twice")
    for folder in ("Filters", "Rendering"):
        for path in sources(folder):
            if path == contract or path.endswith(".xml.in"):
                continue
            for name in set(literals_in(path)) & set(names):
                check(False, f"{rel(path)}: spells the particle array name \"{name}\" (use vtkPBVRParticleFields)")


def check_methods():
    table = os.path.join(root, "Filters", "Core", "pbvr_method.h")
    with open(table, encoding="utf-8") as f:
        rows = re.findall(r'X\((PBVR_[A-Z_]+), (\d+), "([^"]*)", "([^"]*)", ([01])\)', f.read())
    check(len(rows) >= 5, f"{rel(table)}: {len(rows)} methods read")
    check([int(r[1]) for r in rows] == list(range(len(rows))), f"{rel(table)}: numbers not 0 .. n - 1")
    labels = {r[3] for r in rows if " " in r[3] or "(" in r[3]} | {r[3] for r in rows}
    for folder in ("Filters", "Rendering", "xml"):
        for path in sources(folder):
            if path == table:
                continue
            spelt = set(literals_in(path)) if not path.endswith(".xml.in") else set(
                re.findall(r'<Entry value="\d+" text="([^"]*)"', open(path, encoding="utf-8").read()))
            for label in spelt & labels:
                check(False, f"{rel(path)}: spells the method label \"{label}\" (the table's alone)")


check_sizes()
check_names()
check_methods()
for f in failures:
    print("FAILED:", f)
print(f"{passes} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
