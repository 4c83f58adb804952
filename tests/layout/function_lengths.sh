#!/usr/bin/env bash
# Every production function is at most MAX lines (80), lambdas counted in their enclosing function:
# universal-ctags gives each function definition's first and last line. Production: the .cpp/.hpp
# outside tests/, bench/ and tools/. Usage: function_lengths.sh SOURCE_ROOT [MAX]. Prints each
# longer function ("lines file function") and exits 1, or exits 0.
set -euo pipefail
root=${1:-.}
max=${2:-80}
cd "$root"
ctags=$(command -v ctags-universal || command -v ctags) || { echo "function_lengths: universal-ctags is not installed" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' | grep -vE '^(tests|bench|tools)/')
tags=$("$ctags" --languages=C++ --kinds-C++=f --fields=+ne -o - "${files[@]}")
# A definition without end: (a declaration-like entry) is not measured; but a ctags that emits no
# end: at all would make every function pass, so that fails.
measured=$(printf '%s\n' "$tags" | awk -F'\t' '{ for (i = 4; i <= NF; i++) if ($i ~ /^end:/) { n++; break } } END { print n + 0 }')
if [ "$measured" -eq 0 ]; then
  echo "function_lengths: ctags gave no function an end: line ($(printf '%s\n' "$tags" | grep -c . || true) entries): nothing measured" >&2
  exit 1
fi
long=$(printf '%s\n' "$tags" |
  awk -F'\t' -v max="$max" '{
    start = ""; end = ""
    for (i = 4; i <= NF; i++) { if ($i ~ /^line:/) start = substr($i, 6); if ($i ~ /^end:/) end = substr($i, 5) }
    if (end != "" && end - start + 1 > max) print end - start + 1 "\t" $2 "\t" $1
  }' | sort -rn)
if [ -n "$long" ]; then
  echo "$long"
  echo "function_lengths: $(echo "$long" | wc -l) function(s) over $max lines"
  exit 1
fi
echo "function_lengths: no production function over $max lines ($measured functions measured in ${#files[@]} files)"
