#!/usr/bin/env bash
# No top-level folder holds more than MAX percent (25) of the production lines: the .cpp/.hpp
# outside tests/, bench/ and tools/, counted by wc -l. Usage: floor_sizes.sh SOURCE_ROOT [MAX].
# Prints each folder's share; exits 1 when one is over.
set -euo pipefail
cd "${1:-.}"
max=${2:-25}
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' | grep -vE '^(tests|bench|tools)/')
total=$(cat "${files[@]}" | wc -l)
over=0
for folder in $(printf '%s\n' "${files[@]}" | cut -d/ -f1 | sort -u); do
  lines=$(printf '%s\n' "${files[@]}" | grep "^$folder/" | xargs cat | wc -l)
  share=$((100 * lines / total))
  printf '%-12s %6d lines  %3d %%\n' "$folder" "$lines" "$share"
  if [ $((100 * lines)) -gt $((max * total)) ]; then
    echo "floor_sizes: $folder/ holds more than $max % of the $total production lines"
    over=1
  fi
done
exit $over
