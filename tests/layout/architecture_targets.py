#!/usr/bin/env python3
"""docs/architecture.md's targets table against the build: every library and executable target
outside tests/ has a row, in the folder whose CMakeLists.txt defines it, and no row names a target
that does not exist.

The targets are read from the CMakeLists.txt files (add_library, add_executable, idlc_generate, pybind11_add_module),
conditional ones included, so the check does not depend on what this machine can build.

Usage: architecture_targets.py SOURCE_ROOT. Prints what to add or remove and exits 1, or exits 0.
"""
import pathlib
import re
import sys

DOC = "docs/architecture.md"
DEFINITION = re.compile(r"^\s*(add_library|add_executable|idlc_generate|pybind11_add_module)\s*\(\s*(?:TARGET\s+)?([A-Za-z0-9_.+-]+)(.*)$")
TABLE_HEADER = re.compile(r"^\|\s*target\s*\|\s*folder\s*\|")
NAME = re.compile(r"^`?([A-Za-z0-9_.+-]+)`?")


def defined_targets(root):
    """{target: (folder, 'file:line')} of every target a CMakeLists.txt outside tests/ defines."""
    targets = {}
    for cmake in sorted(root.rglob("CMakeLists.txt")):
        rel = cmake.relative_to(root)
        top = rel.parts[0]
        if top == "tests" or top.startswith("build") or top.startswith("."):
            continue
        for number, line in enumerate(cmake.read_text().splitlines(), 1):
            m = DEFINITION.match(line.split("#", 1)[0])
            if not m or "${" in m.group(2):
                continue
            if re.search(r"\b(IMPORTED|ALIAS)\b", m.group(3)):
                continue  # someone else's target under our name
            folder = rel.parent.as_posix() if rel.parent.parts else "."
            targets[m.group(2)] = (folder, f"{rel}:{number}")
    return targets


def documented_targets(root):
    """{target: (folder, line)} of the rows of the targets table ("| target | folder | links |")."""
    rows = {}
    lines = (root / DOC).read_text().splitlines()
    start = next((i for i, l in enumerate(lines) if TABLE_HEADER.match(l)), None)
    if start is None:
        return None
    for number in range(start + 2, len(lines)):  # past the header and its |---| line
        line = lines[number]
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 2:
            continue
        for piece in cells[0].split(","):  # "tdswitch_x (interface), tdswitch_y"
            m = NAME.match(piece.strip())
            if m:
                rows[m.group(1)] = (cells[1].strip("`"), number + 1)
    return rows


def check(root):
    defined = defined_targets(root)
    documented = documented_targets(root)
    if documented is None:
        return [f'{DOC}: no targets table (a table whose header is "| target | folder | links |")']
    errors = []
    for name, (folder, where) in sorted(defined.items()):
        if name not in documented:
            errors.append(f"{DOC}: target {name} ({where}) is missing from the targets table: add the row "
                          f"| {name} | {folder} | <what it links> |")
        elif documented[name][0] != folder:
            errors.append(f"{DOC}:{documented[name][1]}: target {name} is listed under folder "
                          f"'{documented[name][0]}', but {where} defines it: write '{folder}'")
    for name, (_, line) in sorted(documented.items()):
        if name not in defined:
            errors.append(f"{DOC}:{line}: the targets table names {name}, which no CMakeLists.txt outside tests/ "
                          f"defines: remove it (or correct the name)")
    return errors


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    errors = check(root)
    for e in errors:
        print("architecture_targets: " + e)
    if errors:
        print(f"architecture_targets: {len(errors)} difference(s) between {DOC} and the CMakeLists.txt files")
        return 1
    print(f"architecture_targets: {DOC} names every target outside tests/, and only those")
    return 0


if __name__ == "__main__":
    sys.exit(main())
