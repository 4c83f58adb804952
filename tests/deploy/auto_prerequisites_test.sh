# Without --llp and --hlp, tdswitch-launch trains them in-process first (OUT/pretrain,
# OUT/switch-train), as `tdswitch run X-deploy` does, and the result equals that run.
source "$(dirname "$0")/common.sh"
args=(--episodes 5 --set auto.pretrain_episodes=200 --set auto.switch_train_episodes=50 --set switch_train.validate_every=0 --quiet)
timeout 120 "$TDSWITCH_BIN/tdswitch" run hallway-deploy --out "$T/inproc" "${args[@]}"
timeout 120 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/dds" --run "$RUN_PREFIX-auto" "${args[@]}" \
  || { tail -n 5 "$T"/dds/logs/*.log >&2; fail "tdswitch-launch failed"; }
[ -f "$T/dds/pretrain/policies/llp.tdp" ] && [ -f "$T/dds/switch-train/policies/hlp.tdp" ] || fail "no prerequisites trained"
cmp "$T/inproc/episodes.csv" "$T/dds/episodes.csv" || fail "episodes.csv differ"
# The policy files of `tdswitch run` (the nodes' parts merged), and they are accepted back by --llp/--hlp.
for f in llp hlp; do cmp "$T/inproc/policies/$f.tdp" "$T/dds/policies/$f.tdp" || fail "policies/$f.tdp differs from tdswitch run's"; done
grep -q '"status": "complete"' "$T/dds/run.json" || fail "run.json does not say complete"
timeout 120 "$TDSWITCH_BIN/tdswitch" run hallway-deploy --out "$T/again" --episodes 2 --quiet \
  --llp "$T/dds/policies/llp.tdp" --hlp "$T/dds/policies/hlp.tdp" || fail "the launch's policy files are refused by --llp/--hlp"
echo "OK: prerequisites trained in-process, deployed run equal to tdswitch run"
