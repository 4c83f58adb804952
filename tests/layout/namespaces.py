#!/usr/bin/env python3
"""One namespace per folder, and no namespace in two folders.

Every C++ source's `namespace` declarations are read (comments, strings and preprocessor lines
skipped, braces followed, so nested and anonymous namespaces are known for what they are), and:
  - each namespace a file opens at file scope is its folder's (NAMESPACES) or nested in it; bin/ and
    bench/ hold mains and benchmarks and open none but anonymous ones;
  - no named namespace is declared in two folders (`namespace tdswitch::a::b` declares tdswitch::a
    too); what an anonymous namespace holds is the file's own;
  - every folder with sources has an entry in NAMESPACES, and every entry's namespace is declared
    in its folder.
tests/<folder>/ counts as <folder> (a test helper namespace is nested in the namespace of the
folder whose tests declare it), as in include_edges.py.

Usage: namespaces.py SOURCE_ROOT. Prints every file and namespace out of place and exits 1, or exits 0.
"""
import collections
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
    "fuzz": "tdswitch::fuzz",  # tests/fuzz only: what the fuzzers share
}
# Folders of mains and benchmarks: no namespace of their own (anonymous ones only).
NO_NAMESPACE = {"bin", "bench"}
SOURCES = (".cpp", ".hpp", ".h", ".cc")
SKIPPED_TOPS = ("build", "docs", "cmake", "scripts", "idl", "configs", "examples")

# Comments, literals (raw strings first) and preprocessor lines, which declare nothing; then tokens.
NOISE = re.compile(r'//[^\n]*|/\*.*?\*/|R"([^(\s]*)\(.*?\)\1"|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\''
                   r'|^[ \t]*#(?:[^\n]*\\\n)*[^\n]*', re.S | re.M)
TOKEN = re.compile(r"[A-Za-z_]\w*|::|[{};=]|\[\[.*?\]\]")


def blank(match):
    """The matched text as spaces, its newlines kept, so that line numbers stay right."""
    return re.sub(r"[^\n]", " ", match.group(0))


def declarations(text):
    """[(namespace, line, at_file_scope)] of every named namespace the text declares, with its full
    name; none of those inside an anonymous namespace (they are the file's own)."""
    code = NOISE.sub(blank, text)
    tokens = [(m.group(0), code.count("\n", 0, m.start()) + 1) for m in TOKEN.finditer(code)]
    found = []
    stack = []  # per open brace: None, or the namespace it opens as (full name, inside an anonymous one)
    i = 0
    while i < len(tokens):
        word, line = tokens[i]
        if word == "namespace" and (i == 0 or tokens[i - 1][0] != "using"):
            j, parts = i + 1, []
            while j < len(tokens) and tokens[j][0] not in ("{", "=", ";"):
                if tokens[j][0] not in ("::", "inline") and not tokens[j][0].startswith("[["):
                    parts.append(tokens[j][0])
                j += 1
            if j < len(tokens) and tokens[j][0] == "{":  # not an alias `namespace fs = ...;`
                enclosing = next((s for s in reversed(stack) if s is not None), None)
                outer, anonymous = enclosing or ("", False)
                name = "::".join(([outer] if outer else []) + parts)
                if parts and not anonymous:
                    found.append((name, line, enclosing is None))
                stack.append((name, anonymous or not parts))
            i = j + 1
            continue
        if word == "{":
            stack.append(None)
        elif word == "}" and stack:
            stack.pop()
        i += 1
    return found


def folders_of(root, path):
    """(the NAMESPACES or NO_NAMESPACE entry that applies, the top folder), or (None, top)."""
    parts = path.relative_to(root).parts
    if parts[0] == "tests":
        parts = parts[1:]
    for n in (2, 1):
        key = "/".join(parts[:n])
        if len(parts) > n and (key in NAMESPACES or key in NO_NAMESPACE):
            return key, parts[0]
    return None, parts[0]


def sources(root):
    for top in sorted(p for p in root.iterdir() if p.is_dir()):
        if top.name.startswith(".") or top.name.startswith(SKIPPED_TOPS):
            continue
        yield from sorted(f for f in top.rglob("*") if f.suffix in SOURCES and f.is_file())


def check(root):
    errors = []
    declared_in = collections.defaultdict(dict)  # namespace -> {top folder: "file:line"}
    unmapped = set()
    for f in sources(root):
        rel = f.relative_to(root).as_posix()
        folder, top = folders_of(root, f)
        if folder is None:
            unmapped.add(str(pathlib.PurePath(rel).parent))
            continue
        for name, line, at_file_scope in declarations(f.read_text(errors="replace")):
            where = f"{rel}:{line}"
            if at_file_scope:
                if folder in NO_NAMESPACE:
                    errors.append(f"{where}: namespace {name} in {folder}/, which holds mains only: no namespace there")
                elif name != NAMESPACES[folder] and not name.startswith(NAMESPACES[folder] + "::"):
                    errors.append(f"{where}: namespace {name} in {folder}/: its namespace is {NAMESPACES[folder]}")
            parts = name.split("::")
            for n in range(2 if parts[0] == "tdswitch" else 1, len(parts) + 1):
                declared_in["::".join(parts[:n])].setdefault(top, where)
    for name, tops in sorted(declared_in.items()):
        if len(tops) > 1:
            errors.append(f"namespace {name} is declared in {len(tops)} folders: " +
                          ", ".join(f"{t}/ ({w})" for t, w in sorted(tops.items())))
    for d in sorted(unmapped):
        errors.append(f"{d}/: a folder with sources but no namespace (add it to NAMESPACES or NO_NAMESPACE)")
    for folder, name in sorted(NAMESPACES.items()):
        top = folder.split("/")[0]
        if (root / folder).is_dir() and top not in declared_in.get(name, {}):
            errors.append(f"{folder}/: declares no namespace {name} (NAMESPACES is out of date)")
    return errors


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    errors = check(root)
    for e in errors:
        print("namespaces: " + e)
    if errors:
        print(f"namespaces: {len(errors)} problem(s); the folder -> namespace mapping is in tests/layout/namespaces.py")
        return 1
    print(f"namespaces: {len(NAMESPACES)} folders, each with its own namespace")
    return 0


if __name__ == "__main__":
    sys.exit(main())
