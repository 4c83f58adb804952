#!/usr/bin/env bash
# One command for a fresh Debian machine: install what is missing, build, then either run the main
# job with the embedded defaults (`main`) or run every test (`test`).
#   bash scripts/quickstart.sh main     # tdswitch-launch hallway-deploy -> out/hallway-deploy/
#   bash scripts/quickstart.sh test
set -euo pipefail
cd "$(dirname "$0")/.."

what=${1:-main}
case "$what" in main|test) ;; *) echo "usage: $0 main|test" >&2; exit 2 ;; esac

packages=(cmake make g++ libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev
          cyclonedds-dev cyclonedds-tools libboost-context-dev libfuzzylite-dev tmux rt-tests
          libgtest-dev libgmock-dev libbenchmark-dev python3 python3-matplotlib openssl libssl-dev iproute2
          pybind11-dev python3-dev python3-numpy python3-pytest  # the Python package (docs/python.md)
          fastddsgen libfastrtps-dev default-jre-headless  # the Fast DDS controller (docs/protocol.md)
          libcpp-httplib-dev libjs-dygraphs)  # tdswitch-monitor serve: its HTTP server and its charts
# The tests also capture the wire (deploy.wire), count function lengths (layout.function_lengths)
# drive serve's page in headless Chromium (deploy.monitor_serve_browser) and run a sweep on a one-node
# Slurm cluster (cli.slurm_sweep).
[ "$what" = test ] && packages+=(tshark universal-ctags chromium chromium-driver python3-selenium
                                  slurm-wlm munge)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  # tshark (the test deploy.wire) asks whether non-root users may capture: answer no, before apt-get.
  if printf '%s\n' "${missing[@]}" | grep -qx tshark; then
    echo "wireshark-common wireshark-common/install-setuid boolean false" | $sudo debconf-set-selections
  fi
  $sudo apt-get install -y --no-install-recommends "${missing[@]}" \
    || { $sudo apt-get update && $sudo apt-get install -y --no-install-recommends "${missing[@]}"; }
fi

# A full disk fails the build or the tests far from the cause ("No space left on device" in a test
# log): say so up front. Measured on a clean clone: the build takes about 0.1 GB and the tests add
# about 0.2 GB at their peak; 1 GB leaves room.
need_mb=1024
for dir in . "${TMPDIR:-/tmp}"; do
  free_mb=$(df -Pm "$dir" | awk 'NR == 2 {print $4}')
  if [ "${free_mb:-0}" -lt "$need_mb" ]; then
    echo "quickstart: only ${free_mb:-0} MB free on the file system of $dir; the build and the tests need about $need_mb MB" >&2
    exit 1
  fi
done

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$jobs"

if [ "$what" = main ]; then
  # The deployed stack: plant, two controllers and the team switch as processes over DDS, lockstep.
  build/bin/tdswitch-launch hallway-deploy --out out/hallway-deploy --pace lockstep
  build/bin/tdswitch-plot out/hallway-deploy
  echo "results: out/hallway-deploy/ (summary.json, episodes.csv, plot.png, logs/)"
else
  ctest --test-dir build --output-on-failure -j "$jobs" --timeout 900
fi
