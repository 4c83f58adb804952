# What crosses the wire (issue 25, docs/deploy.md "What crosses the wire in clear"): tshark captures
# loopback during a plain and a --secure lockstep launch, each in a domain of its own (so that no
# other test's traffic is in the capture: the capture filter is the domain's 250 RTPS ports), and
# counts RTPS submessages with tshark's display filters:
#   - plain: user DATA submessages (rtps.sm.id 0x15 from user writers, entity kind 0x02 or 0x03),
#     and the run id (the canary: it is in every sample's run field) inside such frames;
#   - secure: no user DATA in plaintext, SEC_* submessages (0x30-0x34), and no frame that carries
#     the run id in clear (not SPDP, not the handshake, not a sample);
# and while the secure run is live, tdswitch-monitor list with the deployment's folder lists it with
# its roles (not a participant whose certificate names another role than it claims), and without
# credentials sees no run.
# Exit 77 (skipped) only when tshark is missing or cannot capture on lo.
source "$(dirname "$0")/common.sh"
if ! command -v tshark >/dev/null; then
  echo "SKIP: no tshark (scripts/quickstart.sh test installs it)"
  exit 77
fi
MON="$TDSWITCH_BIN/tdswitch-monitor"

# Domains 91 and 92: RTPS ports 7400 + 250 d (standard mapping), below the ephemeral port range.
domain_ports() { local base=$((7400 + 250 * $1)); echo "$base-$((base + 249))"; }

CAP_PID=
start_capture() {  # $1: file, $2: domain; 0 once tshark captures, 1 if it exited, 2 if silent for 20 s
  local err="$1.err"
  tshark -i lo -f "udp portrange $(domain_ports "$2")" -w "$1" -q > /dev/null 2> "$err" & CAP_PID=$!
  STARTED+=("$CAP_PID")
  local i
  for i in $(seq 1 200); do
    grep -q "Capturing on" "$err" 2>/dev/null && return 0
    kill -0 "$CAP_PID" 2>/dev/null || return 1
    sleep 0.1
  done
  return 2
}
stop_capture() {  # SIGINT: tshark stops its dumpcap and closes the file; SIGKILL after 10 s
  [ -n "$CAP_PID" ] || return 0
  kill -INT "$CAP_PID" 2>/dev/null || true
  local i
  for i in $(seq 1 100); do kill -0 "$CAP_PID" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$CAP_PID" 2>/dev/null && kill -9 "$CAP_PID" 2>/dev/null
  wait "$CAP_PID" 2>/dev/null || true
  CAP_PID=
}
trap 'stop_capture; cleanup' EXIT
# Frames of capture $1 that match the display filter $2 (a filter tshark refuses fails the test).
count() {
  local n
  n=$(timeout 120 tshark -r "$1" -Y "$2" -T fields -e frame.number 2> "$T/tshark.err" | wc -l) \
    || fail "tshark -Y '$2': $(grep -v 'Running as user' "$T/tshark.err")"
  echo "$n"
}

# Can tshark capture here at all? (Not root and no capture capability: skip, saying why.)
set +e
start_capture "$T/probe.pcapng" 91
rc=$?
set -e
if [ $rc -eq 1 ]; then
  echo "SKIP: tshark cannot capture on lo: $(grep -v 'Running as user' "$T/probe.pcapng.err" | head -n 3 | tr '\n' ' ')"
  exit 77
fi
[ $rc -eq 0 ] || fail "tshark started but did not capture within 20 s: $(cat "$T/probe.pcapng.err")"
stop_capture

make_policies hallway
timeout 30 "$TDSWITCH_BIN/tdswitch-certs" "$T/certs" >/dev/null || fail "tdswitch-certs failed"
[ -s "$T/certs/plant/discovery.key" ] || fail "tdswitch-certs wrote no discovery.key"
cmp -s "$T/certs/plant/discovery.key" "$T/certs/controller-diana/discovery.key" || fail "discovery.key differs between identities"
args=(--pace lockstep --seed 7 --llp "$LLP" --hlp "$HLP" --quiet)
USER_DATA='rtps.sm.id == 0x15 && (rtps.sm.wrEntityId.entityKind == 0x02 || rtps.sm.wrEntityId.entityKind == 0x03)'
SEC='rtps.sm.id in {0x30, 0x31, 0x32, 0x33, 0x34}'  # SEC_BODY, SEC_PREFIX, SEC_POSTFIX, SRTPS_PREFIX, SRTPS_POSTFIX

# ---- plain ------------------------------------------------------------------------------------------
plain_run="${RUN_PREFIX}-wireplain"
start_capture "$T/plain.pcapng" 91 || fail "tshark did not start: $(cat "$T/plain.pcapng.err")"
timeout 120 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/plain" --run "$plain_run" --domain 91 \
  --episodes 5 "${args[@]}" || { tail -n 5 "$T"/plain/logs/*.log >&2; fail "plain tdswitch-launch failed"; }
stop_capture
p_frames=$(count "$T/plain.pcapng" rtps)
p_data=$(count "$T/plain.pcapng" "$USER_DATA")
p_sec=$(count "$T/plain.pcapng" "$SEC")
p_canary=$(count "$T/plain.pcapng" "frame contains \"$plain_run\"")
p_canary_data=$(count "$T/plain.pcapng" "($USER_DATA) && frame contains \"$plain_run\"")
p_identity=$(count "$T/plain.pcapng" "frame contains \"tdswitch:$plain_run:plant\"")
echo "plain:  $p_frames RTPS frames, $p_data with user DATA, $p_sec with SEC_*; run id in $p_canary frames" \
     "($p_canary_data of them user DATA); identity tdswitch:<run>:plant in $p_identity"
[ "$p_frames" -gt 0 ] || fail "the plain capture holds no RTPS frame: is the dissector on?"
[ "$p_data" -gt 0 ] || fail "the plain run shows no user DATA submessage"
[ "$p_canary_data" -gt 0 ] || fail "the run id (canary) is in no plain user DATA frame: the canary proves nothing"
[ "$p_identity" -gt 0 ] || fail "a plain run must keep its plain identity in SPDP (other vendors read it)"
[ "$p_sec" -eq 0 ] || fail "the plain run shows SEC_* submessages"

# ---- secure -----------------------------------------------------------------------------------------
sec_run="${RUN_PREFIX}-wiresecret"
start_capture "$T/secure.pcapng" 92 || fail "tshark did not start: $(cat "$T/secure.pcapng.err")"
# A participant with controller-diana's certificate that claims the role "probe": its sealed identity
# opens, but its certificate names another role, so no node and no monitor counts it.
timeout 60 "$PROBE" "$sec_run" 10 --domain 92 --secure "$T/certs" --identity controller-diana \
  > "$T/probe.txt" 2> "$T/probe.err" & STARTED+=($!); probe=$!
timeout 120 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/secure" --run "$sec_run" --domain 92 \
  --secure "$T/certs" --episodes 20 "${args[@]}" > "$T/secure.out" 2>&1 & STARTED+=($!); launch=$!
# While it runs: a monitor without credentials sees no run at all (for 5 s) ...
timeout 30 "$MON" --domain 92 --timeout 5 list > "$T/mon_anon.txt" 2> "$T/mon_anon.err" & STARTED+=($!); anon=$!
# ... and the deployment's monitor lists it, with its roles.
timeout 60 "$MON" --domain 92 --secure "$T/certs" --run "$sec_run" --timeout 30 list > "$T/mon_secure.txt" 2> "$T/mon_secure.err" \
  || fail "the secure monitor did not list the run: $(cat "$T/mon_secure.err")"
set +e
wait "$anon"
anon_rc=$?
set -e
kill -0 "$launch" 2>/dev/null || fail "the secure run ended before the monitors were done: the check proves nothing"
wait "$launch" || { cat "$T/secure.out" >&2; tail -n 5 "$T"/secure/logs/*.log >&2; fail "secure tdswitch-launch failed"; }
stop_capture
for role in plant controller/diana controller/sharon switch/team launcher; do
  grep -q "^    $role " "$T/mon_secure.txt" || fail "the secure monitor does not list $role: $(cat "$T/mon_secure.txt")"
done
wait "$probe" || fail "the probe failed: $(cat "$T/probe.err")"
grep -q "^    probe " "$T/mon_secure.txt" && fail "a role its certificate does not name was accepted: $(cat "$T/mon_secure.txt")"
[ "$(grep -c "^    controller/diana " "$T/mon_secure.txt")" -eq 1 ] || fail "controller/diana listed other than once: $(cat "$T/mon_secure.txt")"
[ "$anon_rc" -ne 0 ] || fail "an unauthenticated monitor lists a secure run: $(cat "$T/mon_anon.txt")"
grep -q "no tdswitch run visible" "$T/mon_anon.err" || fail "unauthenticated monitor: $(cat "$T/mon_anon.err" "$T/mon_anon.txt")"
s_frames=$(count "$T/secure.pcapng" rtps)
s_data=$(count "$T/secure.pcapng" "$USER_DATA")
s_sec=$(count "$T/secure.pcapng" "$SEC")
s_canary=$(count "$T/secure.pcapng" "frame contains \"$sec_run\"")
s_sealed=$(count "$T/secure.pcapng" 'frame contains "tdswitch-sealed:1:"')
# What DDS Security leaves in clear (docs/deploy.md lists it; counted, not checked): the
# certificate's subject (identity token, certificates), the process names Cyclone announces, and the
# permissions documents (they name the topics).
s_cn=$(count "$T/secure.pcapng" 'frame contains "controller-diana"')
s_proc=$(count "$T/secure.pcapng" 'frame contains "tdswitch-controller"')
s_topic=$(count "$T/secure.pcapng" 'frame contains "tdswitch_AgentCommand"')
s_agent=$(count "$T/secure.pcapng" 'frame contains "sharon"')
echo "secure: $s_frames RTPS frames, $s_data with plaintext user DATA, $s_sec with SEC_*; run id in $s_canary frames;" \
     "sealed identities in $s_sealed; in clear (DDS Security): the certificate name controller-diana in $s_cn," \
     "the process name tdswitch-controller in $s_proc, the topic name tdswitch_AgentCommand in $s_topic, sharon in $s_agent"
[ "$s_frames" -gt 0 ] || fail "the secure capture holds no RTPS frame"
[ "$s_data" -eq 0 ] || fail "$s_data plaintext user DATA submessages under --secure"
[ "$s_sec" -gt 0 ] || fail "no SEC_* submessage under --secure"
[ "$s_canary" -eq 0 ] || fail "$s_canary frames carry the run id '$sec_run' in clear under --secure"
[ "$s_sealed" -gt 0 ] || fail "no sealed identity in the secure capture"
echo "OK: plain shows user DATA and the run id in samples; secure shows none of it, SEC_* instead; monitor: listed with"
echo "    the deployment's folder, invisible without"
