#!/usr/bin/env python3
"""The floors of docs/architecture.md as include edges between folders, checked over the sources.

A folder includes only from its own floor or below (docs/architecture.md has the picture). The build
already refuses most forbidden includes (each target exports only its own folder), but a target
that links more than its floor allows would hide one: this test reads the edges off the sources.

Usage: include_edges.py SOURCE_ROOT. Prints every forbidden edge and exits 1, or exits 0.
"""
import pathlib
import re
import sys

# Which folders each folder may include from (its own is always allowed). Bottom up:
#   floor 1  facl, runtime                        (independent of each other)
#   floor 2  messages, plant, controllers, switch (the domain; messages is their shared vocabulary)
#   floor 3  deploy, monitor                      (the DDS side; monitor reads only)
#   floor 4  assembly                             (config, settings, the game and components it builds)
#   floor 5  experiments                          (the three protocols in one process, run outputs)
#   floor 6  studies, launch                      (many runs and their verdicts; a deployed run's nodes)
#   floor 7  bin                                  (every executable's main)
#            python                               (the Python package's C++ module: no DDS)
# assembly, experiments and studies stand on the domain only: `tdswitch` links no DDS.
FLOOR_1 = {"facl", "runtime"}
DOMAIN = {"messages", "plant", "controllers", "switch"}
ALLOWED = {
    "facl": set(),
    "runtime": set(),
    "messages": {"facl"},
    "plant": {"messages", "facl"},
    "controllers": {"messages", "facl"},
    "switch": {"messages", "facl"},
    "deploy": FLOOR_1 | DOMAIN,
    "monitor": {"runtime", "messages", "facl"},
    "assembly": {"facl"} | DOMAIN,
    "experiments": {"facl", "assembly"} | DOMAIN,
    "studies": {"facl", "assembly", "experiments"} | DOMAIN,
    "launch": FLOOR_1 | DOMAIN | {"deploy", "monitor", "assembly", "experiments"},
    "bin": FLOOR_1 | DOMAIN | {"deploy", "monitor", "assembly", "experiments", "studies", "launch"},
    "python": {"facl", "assembly", "experiments", "studies"} | DOMAIN,
    "bench": FLOOR_1 | DOMAIN | {"deploy", "monitor", "assembly", "experiments", "studies", "launch"},
}
# The floors without the middleware: no DDS header, no generated topic type.
NO_DDS = {"facl", "messages", "plant", "controllers", "switch", "assembly", "experiments", "studies", "python"}
GENERATED = {"tdswitch.h"}  # idlc's output (idl/), reached through tdswitch_runtime only
DDS_USERS = {"runtime", "deploy", "monitor", "launch", "bin", "bench"}

# Two generated codes of idl/tdswitch.idl, both named tdswitch.h: idlc's (Cyclone, above) and
# fastddsgen's (Fast DDS, deploy/fastdds/CMakeLists.txt), which only deploy/fastdds/ includes, as
# "fastdds_types/...". The Fast DDS controller reaches no Cyclone: from its sources (FASTDDS_ROOTS),
# following includes through the tree, no idlc tdswitch.h, no <dds/...>, and of runtime/ only the
# DDS-free CPU pinning, the stop signal and the topic table (names and QoS values).
FASTDDS_GENERATED_DIR = "fastdds_types/"
FASTDDS_DIR = ("deploy", "fastdds")
FASTDDS_ROOTS = ("deploy/fastdds", "bin/controller_fastdds_main.cpp")
FASTDDS_RUNTIME_OK = {"runtime/cpu_affinity.hpp", "runtime/stop_signal.hpp", "runtime/topic_table.hpp"}

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
SOURCES = (".cpp", ".hpp", ".h", ".cc")


def owner(root, path):
    """The folder whose rules apply: tests/<folder>/x is held to <folder>'s rules."""
    parts = path.relative_to(root).parts
    if parts[0] == "tests" and len(parts) > 2 and parts[1] in ALLOWED:
        return parts[1]
    return parts[0]


def check(root):
    errors = []
    for top in sorted(p for p in root.iterdir() if p.is_dir() and not p.name.startswith(".")):
        # build-*/: other build folders (.gitignore), e.g. bench/fuzz.sh's build-fuzz/
        if top.name in ("build", "tests", "docs", "cmake", "tools", "scripts", "idl") or top.name.startswith("build-"):
            continue
        if any(f.suffix in SOURCES for f in top.rglob("*")) and top.name not in ALLOWED:
            errors.append(f"{top.name}/: a folder with sources but no floor (add it to ALLOWED)")
    files = [f for d in ALLOWED for f in (root / d).rglob("*") if f.suffix in SOURCES]
    files += [f for f in (root / "tests").rglob("*") if f.suffix in SOURCES]
    for f in sorted(files):
        folder = owner(root, f)
        if folder not in ALLOWED:
            continue  # tests/ helpers outside any folder's subtree
        for number, line in enumerate(f.read_text(errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            kind, target = m.groups()
            where = f"{f.relative_to(root)}:{number}"
            in_fastdds = f.relative_to(root).parts[:2] == FASTDDS_DIR
            if target.startswith(FASTDDS_GENERATED_DIR) or (kind == "<" and target.split("/")[0] in ("fastdds", "fastrtps", "fastcdr")):
                if not in_fastdds:
                    errors.append(f'{where}: includes {target} (Fast DDS or its generated types): only deploy/fastdds/ may')
                continue
            if kind == "<":
                if folder in NO_DDS and (target.startswith("dds/") or target.startswith("ddsc/")):
                    errors.append(f'{where}: {folder}/ includes <{target}>: no DDS on this floor (tests/layout/include_edges.py, NO_DDS)')
                continue
            if (f.parent / target).exists() or (f.parts[len(root.parts)] == "tests" and (root / "tests" / target).exists()):
                continue  # beside the file, or a test helper under tests/
            if target in GENERATED:
                if folder not in DDS_USERS:
                    errors.append(f'{where}: {folder}/ includes "{target}" (generated DDS types): no DDS here')
                continue
            dep = target.split("/")[0]
            if "/" not in target:
                errors.append(f'{where}: "{target}" names no folder; write "<folder>/{target}"')
            elif dep != folder and dep not in ALLOWED[folder]:
                allowed = ", ".join(sorted(ALLOWED[folder] | {folder}))
                errors.append(f'{where}: {folder}/ includes "{target}": forbidden edge {folder} -> {dep} '
                              f'({folder}/ may include only {allowed})')
    errors += check_fastdds(root)
    return errors


def resolve(root, f, target):
    """The file a quoted include of the tree names, or None (a system or generated header)."""
    for c in (f.parent / target, root / target, root / "bin" / target):
        if c.is_file():
            return c
    return None


def check_fastdds(root):
    """What the Fast DDS controller's sources reach, transitively, through the tree's headers."""
    errors = []
    todo = []
    for r in FASTDDS_ROOTS:
        p = root / r
        todo += sorted(x for x in p.rglob("*") if x.suffix in SOURCES) if p.is_dir() else ([p] if p.exists() else [])
    seen = set()
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        for number, line in enumerate(f.read_text(errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            kind, target = m.groups()
            where = f"{f.relative_to(root)}:{number}"
            if kind == "<":
                if target.startswith("dds/") or target.startswith("ddsc/"):
                    errors.append(f"{where}: <{target}> reached from the Fast DDS controller: no Cyclone there")
                continue
            if target in GENERATED:
                errors.append(f'{where}: "{target}" (idlc\'s types) reached from the Fast DDS controller')
                continue
            if target.startswith("runtime/") and target not in FASTDDS_RUNTIME_OK:
                errors.append(f'{where}: "{target}" reached from the Fast DDS controller: runtime/ is Cyclone\'s')
                continue
            nxt = resolve(root, f, target)
            if nxt is not None:
                todo.append(nxt)
    return errors


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    errors = check(root)
    for e in errors:
        print("include_edges: " + e)
    if errors:
        print(f"include_edges: {len(errors)} forbidden include(s); the floors are in tests/layout/include_edges.py")
        return 1
    print("include_edges: every include follows the floors")
    return 0


if __name__ == "__main__":
    sys.exit(main())
