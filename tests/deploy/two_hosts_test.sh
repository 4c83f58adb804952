# Several hosts: two network namespaces joined by a veth pair (10.201.0.1/24 | 10.201.0.2/24), the
# plant in one, the controllers and the switch in the other, each with the Cyclone config of
# docs/deploy.md ("Several machines") for its interface. $1: plain or secure (--secure, identities
# from tdswitch-certs). Checks:
#   - lockstep equals in-process byte for byte;
#   - with 1 % of the packets each side sends dropped (Cyclone's Internal/Test/XmitLossiness: the
#     kernel here has no netem and no nftables), lockstep still equals in-process byte for byte, and
#     a real-time run over the lossy link counts its deadline misses;
#   - a cut link (ip link set down) is named by the plant within the 2 s lease (+ the 2 s step
#     timeout, whichever fires first, and a margin);
# Needs root and `ip netns`: otherwise exit 77 (ctest: skipped) saying why. The namespaces and
# everything started in them are removed on every exit (trap).
source "$(dirname "$0")/common.sh"
mode=${1:?plain or secure}
skip() { echo "SKIP: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root for ip netns"
command -v ip > /dev/null || skip "no ip (iproute2)"
A="tds$$a"; B="tds$$b"; VA="tv$$a"; VB="tv$$b"
ip netns add "$A" 2> "$T/netns.err" || skip "ip netns add is not permitted here: $(cat "$T/netns.err")"
ns_cleanup() {
  local ns p
  for ns in "$A" "$B"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$p" 2>/dev/null || true; done
  done
  cleanup
  ip netns del "$A" 2>/dev/null || true
  ip netns del "$B" 2>/dev/null || true
}
trap ns_cleanup EXIT
ip netns add "$B"
ip link add "$VA" netns "$A" type veth peer name "$VB" netns "$B"
ip -n "$A" addr add 10.201.0.1/24 dev "$VA"
ip -n "$B" addr add 10.201.0.2/24 dev "$VB"
for ns in "$A" "$B"; do ip -n "$ns" link set lo up; done
ip -n "$A" link set "$VA" up
ip -n "$B" link set "$VB" up

# $1: interface, $2: XmitLossiness (per mille), $3: more Internal settings -> the XML on stdout
config() {
  cat <<XML
<CycloneDDS xmlns="https://cdds.io/config"><Domain Id="any">
  <General>
    <Interfaces><NetworkInterface name="$1" priority="default" multicast="false"/></Interfaces>
    <AllowMulticast>false</AllowMulticast>
  </General>
  <Discovery><ParticipantIndex>auto</ParticipantIndex>
    <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
    <Peers><Peer address="10.201.0.1"/><Peer address="10.201.0.2"/></Peers>
    <LeaseDuration>2s</LeaseDuration>
    <SPDPInterval>250ms</SPDPInterval>
  </Discovery>
  <Sizing><ReceiveBufferSize>128KiB</ReceiveBufferSize><ReceiveBufferChunkSize>16KiB</ReceiveBufferChunkSize></Sizing>
  <Internal>$3<Test><XmitLossiness>$2</XmitLossiness></Test></Internal>
</Domain></CycloneDDS>
XML
}
config "$VA" 0 "" > "$T/a-0.xml"
config "$VB" 0 "" > "$T/b-0.xml"
# On a lossy link a lost sample is repaired after the writer's next heartbeat: 10 ms, not 100 ms.
config "$VA" 10 "<HeartbeatInterval>10ms</HeartbeatInterval>" > "$T/a-10.xml"
config "$VB" 10 "<HeartbeatInterval>10ms</HeartbeatInterval>" > "$T/b-10.xml"

make_policies hallway
sec=()
if [ "$mode" = secure ]; then
  timeout 30 "$TDSWITCH_BIN/tdswitch-certs" "$T/certs" > /dev/null || fail "tdswitch-certs failed"
  sec=(--secure "$T/certs")
fi
common=(--seed 7 --startup-timeout 20 "${sec[@]}")
for n in 20 3; do
  timeout 120 "$TDSWITCH_BIN/tdswitch" run hallway-deploy --out "$T/inproc$n" --episodes "$n" --seed 7 \
    --llp "$LLP" --hlp "$HLP" --quiet
done

# Starts the controllers and the switch in B and the plant in A. $1: name, $2: loss, $3: episodes,
# more: extra flags for every node (--pace realtime --set ...).
PIDS_B=()
start_pair() {
  local name=$1 loss=$2 n=$3 run="$RUN_PREFIX-$1"
  shift 3
  local extra=("$@")
  mkdir -p "$T/$name"
  PIDS_B=()
  for agent in diana sharon; do
    ip netns exec "$B" timeout 180 "$TDSWITCH_BIN/tdswitch-controller" hallway-deploy --agent "$agent" --run "$run" \
      --episodes "$n" "${common[@]}" ${extra[@]+"${extra[@]}"} --dds-config "$T/b-$loss.xml" --llp "$LLP" --out "$T/$name" --idle-timeout 20 \
      > "$T/$name/controller-$agent.log" 2>&1 &
    STARTED+=($!); PIDS_B+=($!)
  done
  ip netns exec "$B" timeout 180 "$TDSWITCH_BIN/tdswitch-switch" hallway-deploy --agent team --run "$run" \
    --episodes "$n" "${common[@]}" ${extra[@]+"${extra[@]}"} --dds-config "$T/b-$loss.xml" --hlp "$HLP" --out "$T/$name" --idle-timeout 20 \
    > "$T/$name/switch-team.log" 2>&1 &
  STARTED+=($!); PIDS_B+=($!)
  ip netns exec "$A" timeout 180 "$TDSWITCH_BIN/tdswitch-plant" hallway-deploy --run "$run" --episodes "$n" \
    "${common[@]}" ${extra[@]+"${extra[@]}"} --dds-config "$T/a-$loss.xml" --out "$T/$name" --quiet > "$T/$name/plant.log" 2>&1 &
  PLANT=$!
  STARTED+=($PLANT)
}
finish_pair() {  # $1: name; the plant and every node of B must exit 0
  local name=$1 p
  wait "$PLANT" || { tail -n 5 "$T/$name"/*.log >&2; fail "$name: the plant failed"; }
  for p in "${PIDS_B[@]}"; do wait "$p" || { tail -n 5 "$T/$name"/*.log >&2; fail "$name: a node in $B failed"; }; done
}

for loss in 0 10; do
  name="eq$loss"
  episodes=$([ "$loss" -eq 0 ] && echo 20 || echo 3)  # each lost packet costs a lockstep exchange ~40 ms
  t0=$(date +%s%N)
  start_pair "$name" "$loss" "$episodes"
  finish_pair "$name"
  ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  cmp "$T/inproc$episodes/episodes.csv" "$T/$name/episodes.csv" || fail "loss $loss/1000: two-namespace lockstep differs from in-process"
  grep -q '"dropped_invalid": 0' "$T/$name/summary.json" || fail "loss $loss/1000: invalid samples"
  steps=$(grep -o '"steps": [0-9]*' "$T/$name/summary.json" | head -n 1 | grep -o '[0-9]*$')
  resent=$(grep -o '"resent_observations": [0-9]*' "$T/$name/summary.json" | grep -o '[0-9]*$')
  echo "OK ($mode): loss $loss/1000 each way: lockstep across the veth == in-process ($(rows "$T/$name/episodes.csv") rows, $steps exchanges, $resent observations re-sent, $ms ms with start-up)"
done

# Real time over the lossy link: a lost command is a counted deadline miss (the last one is held).
# A VM stall on this shared machine can end a real-time run: a failed attempt is printed and the
# run tried once more (as the loop-timing tests do); the test fails unless an attempt passes.
for attempt in 1 2; do
  rt="rt10-$attempt"
  start_pair "$rt" 10 1 --pace realtime --set hallway.horizon=3
  ok=1
  wait "$PLANT" || ok=0
  for p in "${PIDS_B[@]}"; do wait "$p" || ok=0; done
  [ "$ok" -eq 1 ] && break
  echo "real time over the lossy link, attempt $attempt failed:" >&2
  tail -n 5 "$T/$rt"/*.log >&2
  [ "$attempt" -lt 2 ] || fail "$rt: a node failed in both attempts"
done
misses=$(python3 -c "import json; r = json.load(open('$T/$rt/summary.json'))['realtime']; print(r['deadline_misses'], r['ticks'])")
read -r misses ticks <<< "$misses"
[ "$ticks" -gt 100 ] || fail "real time over the lossy link: only $ticks ticks"
echo "OK ($mode): real time, 1 % loss: $ticks ticks, $misses deadline misses counted"

# The link cut mid-run: the plant names a lost peer within the lease (2 s) or its step timeout (2 s).
start_pair cut 0 5000
for _ in $(seq 300); do
  [ -f "$T/cut/episodes.csv" ] && [ "$(rows "$T/cut/episodes.csv")" -gt 5 ] && break
  sleep 0.1
done
[ -f "$T/cut/episodes.csv" ] || { tail -n 5 "$T/cut"/*.log >&2; fail "cut: no episodes after 30 s"; }
ip -n "$A" link set "$VA" down
cut_at=$(date +%s%N)
set +e
for _ in $(seq 400); do kill -0 "$PLANT" 2>/dev/null || break; sleep 0.05; done  # up to 20 s
wait "$PLANT"
rc=$?
set -e
ms=$(( ($(date +%s%N) - cut_at) / 1000000 ))
[ "$rc" -eq 1 ] || { cat "$T/cut/plant.log" >&2; fail "cut: the plant exited $rc (expected 1, a lost peer)"; }
grep -q -e "controller/" -e "switch/" "$T/cut/plant.log" || { cat "$T/cut/plant.log" >&2; fail "cut: the plant named no peer"; }
[ "$ms" -le 5000 ] || fail "cut: the plant took $ms ms to name the lost peer (lease 2 s, step timeout 2 s)"
n=$(rows "$T/cut/episodes.csv")
[ $(( (n - 1) % 2 )) -eq 0 ] || fail "cut: a partial episode in episodes.csv ($n lines)"
echo "OK ($mode): link cut after $(( (n - 1) / 2 )) episodes: the plant exited 1 after $ms ms: $(grep -h -e 'controller/' -e 'switch/' "$T/cut/plant.log" | tail -n 1)"
