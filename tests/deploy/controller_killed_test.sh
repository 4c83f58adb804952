# A controller killed with SIGKILL mid-run: the plant names the lost participant within 3 s, every
# finished episode is in episodes.csv (a prefix of the in-process twin's), the policy files are
# intact, the launcher exits non-zero naming the child.
source "$(dirname "$0")/common.sh"
make_policies hallway
sum_before=$(md5sum "$LLP" "$HLP")
args=(--episodes 400 --seed 3 --llp "$LLP" --hlp "$HLP" --quiet)
timeout 120 "$TDSWITCH_BIN/tdswitch" run hallway-deploy --out "$T/inproc" "${args[@]}"
timeout 120 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/dds" --run "$RUN_PREFIX-kill" "${args[@]}" \
  > "$T/launch.out" 2>&1 &
launch=$!
STARTED+=($launch)
for _ in $(seq 200); do  # until a few episodes are done
  [ -f "$T/dds/episodes.csv" ] && [ "$(rows "$T/dds/episodes.csv")" -gt 9 ] && break
  sleep 0.1
done
[ -f "$T/dds/episodes.csv" ] || fail "no episodes.csv after 20 s"
victim=$(awk '$1 == "controller/diana" { print $2 }' "$T/dds/logs/pids.txt")
[ -n "$victim" ] || fail "no controller/diana in pids.txt"
kill -9 "$victim"
killed_at=$(date +%s%N)
named=""
for _ in $(seq 60); do
  if grep -q "controller/diana" "$T/dds/logs/plant.log"; then named=$(date +%s%N); break; fi
  sleep 0.05
done
[ -n "$named" ] || { cat "$T/dds/logs/plant.log" >&2; fail "the plant did not name controller/diana within 3 s"; }
ms=$(( (named - killed_at) / 1000000 ))
set +e
wait "$launch"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "tdswitch-launch exited $rc after a child was killed (a lost peer is a runtime failure: 1)"
grep -q "controller/diana" "$T/launch.out" || fail "the launcher did not name the killed child"
n=$(rows "$T/dds/episodes.csv")
[ $(( (n - 1) % 2 )) -eq 0 ] || fail "a partial episode in episodes.csv ($n lines)"
head -n "$n" "$T/inproc/episodes.csv" | cmp - "$T/dds/episodes.csv" || fail "episodes.csv is not a prefix of the in-process run"
[ "$sum_before" = "$(md5sum "$LLP" "$HLP")" ] || fail "policy files changed"
! ls "$T"/dds/policies/*.tmp* > /dev/null 2>&1 || fail "a half-written policy file"
echo "OK: plant named controller/diana ${ms} ms after SIGKILL; $(( (n - 1) / 2 )) finished episodes kept; launcher rc=$rc"
grep -h "error" "$T/dds/logs/plant.log" "$T/launch.out" || true
