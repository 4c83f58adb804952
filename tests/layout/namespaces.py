#!/usr/bin/env python3
"""One namespace per folder: every top-level namespace a source opens is its folder's (or nested in
it), and no two folders share one. tests/<folder>/ is held to <folder>'s namespace, as in
include_edges.py.

The project's namespaces are opened as `namespace tdswitch::<name> {` (nested, anonymous and
`detail` namespaces go inside one); every `namespace tdswitch...` a source opens is checked, so a
bare `namespace tdswitch {` fails too. Aliases (`namespace fs = std::filesystem;`) open nothing.

Usage: namespaces.py SOURCE_ROOT. Prints every source whose namespace is not its folder's and exits 1,
or exits 0.
"""
import pathlib
import re
import sys

# folder -> its namespace. switch/ keeps learning_switch (`switch` is a keyword), messages/ keeps msg.
NAMESPACES = {
    "facl": "tdswitch::facl",
    "runtime": "tdswitch::runtime",
    "messages": "tdswitch::msg",
    "plant": "tdswitch::plant",
    "controllers": "tdswitch::controllers",
    "switch": "tdswitch::learning_switch",
    "deploy": "tdswitch::deploy",
    "deploy/fastdds": "tdswitch::deploy::fastdds",
    "monitor": "tdswitch::monitor",
    "assembly": "tdswitch::assembly",
    "experiments": "tdswitch::experiments",
    "studies": "tdswitch::studies",
    "launch": "tdswitch::launch",
    "python": "tdswitch::python",
}
# Folders of mains and benchmarks: no namespace of their own (they may open none, or an anonymous one).
NO_NAMESPACE = {"bin", "bench"}

TOP_LEVEL = re.compile(r"^\s*namespace\s+(tdswitch(?:::[A-Za-z0-9_:]*)?)\s*\{(?!\s*\})")
SOURCES = (".cpp", ".hpp", ".h", ".cc")


def folder_of(root, path):
    """The folder whose namespace applies (its longest entry in NAMESPACES), or None."""
    parts = path.relative_to(root).parts
    if parts[0] == "tests":
        parts = parts[1:]
    for n in (2, 1):
        key = "/".join(parts[:n])
        if len(parts) > n and (key in NAMESPACES or key in NO_NAMESPACE):
            return key
    return None


def check(root):
    errors = []
    files = [f for d in list(NAMESPACES) + sorted(NO_NAMESPACE) for f in (root / d).glob("*") if f.suffix in SOURCES]
    files += [f for f in (root / "tests").rglob("*") if f.suffix in SOURCES]
    for f in sorted(set(files)):
        folder = folder_of(root, f)
        if folder is None:
            continue  # tests/ helpers outside any folder's subtree
        for number, line in enumerate(f.read_text(errors="replace").splitlines(), 1):
            m = TOP_LEVEL.match(line)
            if not m:
                continue
            name = m.group(1)
            where = f"{f.relative_to(root)}:{number}"
            if folder in NO_NAMESPACE:
                errors.append(f"{where}: namespace {name} in {folder}/, which holds mains only: no namespace there")
                continue
            own = NAMESPACES[folder]
            if name != own and not name.startswith(own + "::"):
                errors.append(f"{where}: namespace {name} in {folder}/: its namespace is {own} "
                              f"(tests/layout/namespaces.py, NAMESPACES)")
    return errors


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    errors = check(root)
    for e in errors:
        print("namespaces: " + e)
    if errors:
        print(f"namespaces: {len(errors)} namespace(s) not their folder's; the mapping is in tests/layout/namespaces.py")
        return 1
    print("namespaces: every folder has its own namespace")
    return 0


if __name__ == "__main__":
    sys.exit(main())
