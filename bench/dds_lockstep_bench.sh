#!/usr/bin/env bash
# Lockstep speed over DDS against the transport's own limit (issue 5, "Speed"):
#   1. ddsperf ping/pong (waitset, one sample in flight) round trips per second, with the same
#      loopback config the nodes embed (passed via CYCLONEDDS_URI);
#   2. tdswitch-launch hallway-deploy --pace lockstep: plant exchanges per second (one exchange =
#      the observations of a step out to both controllers and both commands back) and agent steps
#      per second (round trips plant <-> one controller);
#   3. the same launch with --secure (DDS Security, identities from tdswitch-certs), in the same run.
# Prints both and the ratios. Usage: bench/dds_lockstep_bench.sh [BUILD_DIR] [EPISODES]
set -euo pipefail
BUILD=${1:-$(dirname "$0")/../build}
EPISODES=${2:-30}
BIN=$(cd "$BUILD/bin" && pwd)
T=$(mktemp -d /tmp/tdswitch-bench.XXXXXX)
PONG=""
trap '[ -n "$PONG" ] && kill "$PONG" 2>/dev/null; rm -rf "$T"' EXIT
export CYCLONEDDS_URI='<CycloneDDS><Domain Id="any"><General><Interfaces><NetworkInterface name="lo" priority="default" multicast="false"/></Interfaces><AllowMulticast>false</AllowMulticast><DontRoute>true</DontRoute></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>32</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'

command -v ddsperf > /dev/null || { echo "ddsperf not found (apt-get install cyclonedds-tools)" >&2; exit 2; }
timeout 20 ddsperf -D 9 pong waitset > "$T/pong.out" 2>&1 &
PONG=$!
sleep 0.5
timeout 20 ddsperf -D 7 ping waitset > "$T/ping.out" 2>&1 || true
kill "$PONG" 2>/dev/null || true
PONG=""
# The per-second lines of the last 4 seconds: "cnt N" is round trips in that second.
ddsperf_rt=$(grep -o 'cnt [0-9]*' "$T/ping.out" | awk '{print $2}' | tail -n 4 | awk '{s+=$1; n++} END {if (n) printf "%.0f", s/n; else print 0}')
ddsperf_median=$(grep -o '50% [0-9.]*us' "$T/ping.out" | tail -n 1 | awk '{print $2}')

"$BIN/tdswitch" run hallway-pretrain --out "$T/pre" --episodes 300 --quiet
"$BIN/tdswitch" run hallway-switch-train --out "$T/st" --episodes 100 --llp "$T/pre/policies/llp.tdp" \
  --set switch_train.validate_every=0 --quiet
timeout 300 "$BIN/tdswitch-launch" hallway-deploy --out "$T/dds" --episodes "$EPISODES" --pace lockstep \
  --llp "$T/pre/policies/llp.tdp" --hlp "$T/st/policies/hlp.tdp" --run "bench$$" --quiet
read -r exchanges agent_steps <<< "$(python3 -c "
import json; s = json.load(open('$T/dds/summary.json'))
print('%.0f %.0f' % (s['dds']['steps'] / s['wall_time_s'], s['agent_steps_per_s']))")"
"$BIN/tdswitch-certs" "$T/certs" > /dev/null
timeout 300 "$BIN/tdswitch-launch" hallway-deploy --out "$T/sec" --episodes "$EPISODES" \
  --pace lockstep --llp "$T/pre/policies/llp.tdp" --hlp "$T/st/policies/hlp.tdp" --run "bench$$s" --secure "$T/certs" --quiet
read -r sec_exchanges sec_agent_steps <<< "$(python3 -c "
import json; s = json.load(open('$T/sec/summary.json'))
print('%.0f %.0f' % (s['dds']['steps'] / s['wall_time_s'], s['agent_steps_per_s']))")"
echo "ddsperf ping/pong (waitset):       ${ddsperf_rt} round trips/s (half round trip median ${ddsperf_median:-?})"
echo "lockstep hallway-deploy over DDS:  ${exchanges} plant exchanges/s (2 agents each), ${agent_steps} agent steps/s"
python3 -c "print('ratio exchanges/ddsperf:   %.2f' % ($exchanges / max(1, $ddsperf_rt)))"
python3 -c "print('ratio agent steps/ddsperf: %.2f' % ($agent_steps / max(1, $ddsperf_rt)))"
echo "lockstep with --secure:            ${sec_exchanges} plant exchanges/s, ${sec_agent_steps} agent steps/s"
python3 -c "print('ratio secure/plain:        %.2f' % ($sec_exchanges / max(1, $exchanges)))"
