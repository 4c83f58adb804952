#!/usr/bin/env bash
# Golden runs: the sha256 of episodes.csv of three small runs (pretrain, switch-train, deploy with the
# learned switch on a random schedule), pinned. cli.determinism compares a build with itself; this
# compares it with the bytes of the build the hashes were taken from, so a change to the seeding,
# the normal generator, the dynamics, the learning or the CSV format fails here (and a refactor
# that is meant to keep runs byte-identical is shown to). When a change of the results is meant,
# print the new hashes and paste them below, saying why in the commit:
#   TDSWITCH=build/bin/tdswitch bash tests/cli/golden_test.sh --print
source "$(dirname "$0")/common.sh"
declare -A golden=(
  [pretrain]=c0d9e1ed470ae7a00431ea8b5149f2dc8108a0bfd91a6a69c391758e6cd813d6
  [switch-train]=6f68ff31670680730f466b41125c0c756dec7ac83700b3f70f32a5557cb60c73
  [deploy]=f95596f06588319323914d0e8e4db9815f1666559bf2e29aefc74783f128a94c
)
run() { run_t 120 "$TDSWITCH" run "$@" --quiet; }
run hallway-pretrain --out "$WORK/pretrain" --seed 5 --episodes 200
run hallway-switch-train --out "$WORK/switch-train" --llp "$WORK/pretrain/policies/llp.tdp" --seed 6 --episodes 100 \
  --set switch_train.validate_every=0
run hallway-deploy --out "$WORK/deploy" --llp "$WORK/pretrain/policies/llp.tdp" --hlp "$WORK/switch-train/policies/hlp.tdp" \
  --seed 7 --episodes 200 --set env.schedule=random --set env.change_every=50
if [ "${1:-}" = --print ]; then
  for name in pretrain switch-train deploy; do echo "  [$name]=$(sha256sum < "$WORK/$name/episodes.csv" | cut -d' ' -f1)"; done
  exit 0
fi
bad=0
for name in pretrain switch-train deploy; do
  hash=$(sha256sum < "$WORK/$name/episodes.csv" | cut -d' ' -f1)
  if [ "$hash" = "${golden[$name]}" ]; then
    echo "ok: $name episodes.csv $hash"
  else
    echo "FAIL: $name episodes.csv is $hash, golden ${golden[$name]}; first rows:" >&2
    head -n 3 "$WORK/$name/episodes.csv" >&2
    bad=1
  fi
done
[ "$bad" -eq 0 ] || fail "a golden run changed (if meant: docs/testing.md, Golden values)"
echo "golden runs unchanged"
