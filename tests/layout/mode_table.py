#!/usr/bin/env python3
"""Switch modes are chosen through the mode table (switch/switch_modes), not by comparing names.

In production C++ (every folder but tests/):
  - the quoted names of the modes that are nothing but modes ("success-threshold",
    "scaled-threshold", "cusum", "page-hinkley", "adwin", "oracle") appear only in the table's files;
  - no mode name is compared as a string: `== "learned"`, `"off" !=`, `mode == "...`,
    `std::find(..., "learned")`, `.rfind("learned"` ... outside the table's files.
Comments are stripped first, so a comment may name a mode.

Usage: mode_table.py SOURCE_ROOT. Prints every offending line and exits 1, or exits 0.
"""
import pathlib
import re
import sys

TABLE = {"switch/switch_modes.hpp", "switch/switch_modes.cpp"}
ONLY_MODES = ["success-threshold", "scaled-threshold", "cusum", "page-hinkley", "adwin", "oracle"]
ALL_MODES = ["learned", "off", "on", "threshold"] + ONLY_MODES
NAMES = "|".join(re.escape(m) for m in ALL_MODES)
QUOTED_ONLY = re.compile(r'"(' + "|".join(re.escape(m) for m in ONLY_MODES) + r')"')
COMPARISONS = [
    re.compile(r'(==|!=)\s*"(' + NAMES + r')"'),                 # x == "learned"
    re.compile(r'"(' + NAMES + r')"\s*(==|!=)'),                 # "learned" == x
    re.compile(r'\bmode\w*\s*(==|!=)\s*"'),                      # mode == "anything"
    re.compile(r'\bfind\s*\(.*"(' + NAMES + r')"\s*[,)]'),      # std::find(..., "learned"), s.rfind("learned", 0)
    re.compile(r'\b(starts_with|ends_with|compare)\s*\(\s*"(' + NAMES + r')"'),
]


def strip_comments(text):
    """Drops // and /* */ comments, keeping string literals and the line count."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if c == '"' or c == "'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(text[i:j + 1])
            i = j + 1
        elif text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def main(root):
    root = pathlib.Path(root)
    bad = []
    for path in sorted(list(root.rglob("*.cpp")) + list(root.rglob("*.hpp"))):
        rel = path.relative_to(root).as_posix()
        if rel.split("/")[0] in {"tests", "build"} or rel.startswith("build") or rel in TABLE:
            continue
        for number, line in enumerate(strip_comments(path.read_text(errors="replace")).splitlines(), 1):
            if QUOTED_ONLY.search(line):
                bad.append(f"{rel}:{number}: a mode's name outside the mode table: {line.strip()}")
            elif any(p.search(line) for p in COMPARISONS):
                bad.append(f"{rel}:{number}: a mode compared as a string: {line.strip()}")
    for b in bad:
        print(b)
    if bad:
        print(f"{len(bad)} line(s): choose modes through switch/switch_modes (switch_mode_info, find_switch_mode)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
