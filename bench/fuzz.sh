#!/usr/bin/env bash
# Runs each libFuzzer target (docs/fuzzing.md) for SECONDS (default 600), one after the other, built
# with clang -fsanitize=fuzzer,address,undefined into build-fuzz/ (its own build folder). Prints per
# target: executions, crashes found and where the artifacts went. Not CI: CI replays the committed
# corpora (ctest -L fuzz).
#   bash bench/fuzz.sh                  # every target, 10 minutes each
#   bash bench/fuzz.sh 300 policy_file  # one target, 5 minutes
# Each target fuzzes a working copy of its seed corpus (build-fuzz/fuzz-corpus/<target>/, kept across
# runs); crashes, timeouts and OOMs go to build-fuzz/fuzz-artifacts/<target>/. After a crash the
# target is restarted for the rest of its time (at most 5 crashes each). To replay or add a
# reproducer: build-fuzz/fuzz/<target> FILE; copy it to tests/fuzz/corpus/<target>/ once fixed.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-600}
shift || true
all=(config_yaml config_set policy_file controller_protocol report_aggregator plant_checks)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
case "$seconds" in ''|*[!0-9]*) echo "usage: $0 [SECONDS] [TARGET...]  (targets: ${all[*]})" >&2; exit 2 ;; esac

# clang and its libFuzzer/sanitizer runtimes, from Debian; only this script needs them.
packages=(clang libclang-rt-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get install -y --no-install-recommends "${missing[@]}" \
    || { $sudo apt-get update && $sudo apt-get install -y --no-install-recommends "${missing[@]}"; }
fi

build=${FUZZ_BUILD_DIR:-build-fuzz}  # FUZZ_BUILD_DIR: another build folder (the same options)
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTDSWITCH_FUZZ=ON \
  -DTDSWITCH_BUILD_TESTS=OFF -DTDSWITCH_BUILD_BENCH=OFF -DTDSWITCH_WITH_FUZZYLITE=OFF >/dev/null
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" --target "${targets[@]}"

summary=()
for t in "${targets[@]}"; do
  corpus=$build/fuzz-corpus/$t
  artifacts=$build/fuzz-artifacts/$t
  log=$build/fuzz-logs/$t.log
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  cp -n tests/fuzz/corpus/"$t"/* "$corpus"/ 2>/dev/null || true
  before=$(find "$artifacts" -type f | wc -l)
  : > "$log"
  executions=0 crashes=0
  deadline=$(( $(date +%s) + seconds ))
  echo "== $t: $seconds s (log: $log)"
  while :; do
    left=$(( deadline - $(date +%s) ))
    [ "$left" -gt 0 ] || break
    rc=0
    "$build/fuzz/$t" -max_total_time="$left" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$artifacts/" "$corpus" >"$log.run" 2>&1 || rc=$?
    cat "$log.run" >>"$log"
    n=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log.run" | awk '{print $2}' | tail -1)
    executions=$(( executions + ${n:-0} ))
    [ "$rc" -eq 0 ] && break
    crashes=$(( crashes + 1 ))
    echo "   crash (exit $rc): $(grep -E 'SUMMARY|fuzz invariant broken|ERROR: libFuzzer' "$log.run" | head -1 | cut -c1-200)"
    [ "$crashes" -lt 5 ] || break
  done
  rm -f "$log.run"
  found=$(( $(find "$artifacts" -type f | wc -l) - before ))
  # libFuzzer's last status line: coverage (edges), features, corpus size (files/bytes).
  last=$(grep -E '^#[0-9]+.*cov: ' "$log" | tail -1)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' | awk '{print $2}')
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' | awk '{print $2}')
  corp=$(echo "$last" | grep -o 'corp: [0-9]*/[0-9]*[a-zA-Z]*' | awk '{print $2}')
  line=$(printf '%-20s %12d executions  %d crashes  cov %s  ft %s  corpus %s  %d new artifacts in %s' "$t" \
    "$executions" "$crashes" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$found" "$artifacts/")
  echo "   $line"
  summary+=("$line")
done
echo
echo "fuzzing summary ($seconds s per target):"
printf '  %s\n' "${summary[@]}"
