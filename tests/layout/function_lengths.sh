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
long=$("$ctags" --languages=C++ --kinds-C++=f --fields=+ne -o - "${files[@]}" |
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
echo "function_lengths: no production function over $max lines (${#files[@]} files)"
