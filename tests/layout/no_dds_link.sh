#!/usr/bin/env bash
# `tdswitch` (the in-process experiments and studies) is built without the middleware: no Cyclone
# DDS or Fast DDS library among the shared objects it loads. Usage: no_dds_link.sh EXECUTABLE.
set -euo pipefail
exe=$1
libs=$(ldd "$exe") || { echo "no_dds_link: ldd cannot read $exe" >&2; exit 2; }
dds=$(grep -E 'libddsc|libcycloneddsidl|libfastrtps|libfastdds|libfastcdr' <<< "$libs" || true)
if [ -n "$dds" ]; then
  echo "no_dds_link: $exe loads DDS libraries:"
  echo "$dds"
  exit 1
fi
echo "no_dds_link: $exe loads no DDS library ($(wc -l <<< "$libs") shared objects)"
