# Isolation: two launches with different run ids (and seeds) at the same time on one machine both
# finish, each equal to its in-process twin.
source "$(dirname "$0")/common.sh"
make_policies hallway
for s in 1 2; do
  timeout 120 "$TDSWITCH_BIN/tdswitch" run hallway-deploy --out "$T/inproc$s" --episodes 20 --seed $s --llp "$LLP" --hlp "$HLP" --quiet
done
cmp -s "$T/inproc1/episodes.csv" "$T/inproc2/episodes.csv" && fail "the two seeds give the same run: no isolation check"
pids=()
for s in 1 2; do
  timeout 120 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/dds$s" --episodes 20 --seed $s --llp "$LLP" --hlp "$HLP" \
    --run "$RUN_PREFIX-iso$s" --quiet &
  pids+=($!)
  STARTED+=($!)
done
for i in 0 1; do wait "${pids[$i]}" || fail "launch $((i + 1)) failed"; done
for s in 1 2; do cmp "$T/inproc$s/episodes.csv" "$T/dds$s/episodes.csv" || fail "run $s differs from its twin"; done
echo "OK: two concurrent runs, each equal to its in-process twin"
