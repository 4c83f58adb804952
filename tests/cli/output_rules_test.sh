# Output rules (issue 13): a run into an OUT that holds another run is refused (exit 2, one line)
# and nothing there changes; --force removes the old results first, so the folder holds the new run
# only (equal to the same run into a fresh folder); an input policy inside OUT is refused even with
# --force; OUT/run.json says how the run ended. The same for tdswitch-launch (refused before any
# node starts).
source "$(dirname "$0")/common.sh"
LAUNCH="$(dirname "$TDSWITCH")/tdswitch-launch"
expect_refusal() {  # expect_refusal "what" "fragment" cmd...
  local what=$1 fragment=$2; shift 2
  local rc=0
  run_t 60 "$@" >"$WORK/out" 2>"$WORK/err" || rc=$?
  [ "$rc" -eq 2 ] || { cat "$WORK/err" >&2; fail "$what: exit $rc, expected 2"; }
  [ "$(wc -l <"$WORK/err")" -eq 1 ] || { cat "$WORK/err" >&2; fail "$what: stderr is not one line"; }
  grep -qF -- "$fragment" "$WORK/err" || { cat "$WORK/err" >&2; fail "$what: stderr lacks '$fragment'"; }
  echo "ok: $what -> $(cat "$WORK/err")"
}
snapshot() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }

A="$WORK/a"
pre=(run hallway-pretrain --episodes 60 --set pretrain.eval_episodes=0 --quiet)
run_t 120 "$TDSWITCH" "${pre[@]}" --out "$A" --seed 1
grep -q '"status": "complete"' "$A/run.json" || fail "run.json does not say complete"
snapshot "$A" > "$WORK/before"

expect_refusal "a second run into the same OUT" "holds the results of another run" "$TDSWITCH" "${pre[@]}" --out "$A" --seed 2
expect_refusal "an --llp inside OUT" "holds the input" \
  "$TDSWITCH" run hallway-deploy --out "$A" --episodes 2 --llp "$A/policies/llp.tdp" --set switch.mode=off --quiet
expect_refusal "an --llp inside OUT, with --force" "holds the input" \
  "$TDSWITCH" run hallway-deploy --out "$A" --episodes 2 --llp "$A/policies/llp.tdp" --set switch.mode=off --quiet --force
cp "$A/policies/llp.tdp" "$WORK/llp.tdp"
expect_refusal "a launch into an OUT holding a run" "holds the results of another run" \
  "$LAUNCH" hallway-deploy --out "$A" --episodes 2 --llp "$WORK/llp.tdp" --set switch.mode=off --quiet --run t$$-out
mkdir -p "$WORK/b"
cp "$A/policies/llp.tdp" "$WORK/b/llp.tdp"
expect_refusal "a launch whose --llp is inside OUT" "holds the input" \
  "$LAUNCH" hallway-deploy --out "$WORK/b" --episodes 2 --llp "$WORK/b/llp.tdp" --set switch.mode=off --quiet --force --run t$$-out
snapshot "$A" | cmp - "$WORK/before" || fail "a refused run changed the earlier run's files"

# --force: the old results go first; what is left is exactly the new run.
echo keep > "$A/notes.txt"  # not a run's output: left alone
run_t 120 "$TDSWITCH" "${pre[@]}" --out "$A" --seed 2 --force
run_t 120 "$TDSWITCH" "${pre[@]}" --out "$WORK/fresh" --seed 2
for f in episodes.csv config.yaml run.json policies/llp.tdp; do
  cmp "$A/$f" "$WORK/fresh/$f" || fail "--force left a mix of two runs: $f differs from a fresh run's"
done
grep -q '"seed": 2' "$A/summary.json" || fail "summary.json is not the new run's"
diff <(cd "$A" && find . -type f ! -name notes.txt | sort) <(cd "$WORK/fresh" && find . -type f | sort) \
  || fail "--force left files of the old run"
[ "$(cat "$A/notes.txt")" = keep ] || fail "--force removed a file that no run writes"
grep -q '"status": "complete"' "$A/run.json" || fail "run.json after --force"
# SIGTERM (as SIGINT; a background job of a script ignores SIGINT) ends a run after the current episode: exit 130, the finished episodes on disk, "interrupted".
C="$WORK/c"
# Not under timeout(1), so that the signal goes to tdswitch itself; bounded anyway: 100k episodes
# take about 12 s here.
"$TDSWITCH" run hallway-pretrain --out "$C" --episodes 100000 --set pretrain.eval_episodes=0 --quiet &
pid=$!
trap 'kill -9 "$pid" 2>/dev/null || true; rm -rf "$WORK"' EXIT
for _ in $(seq 200); do [ -f "$C/episodes.csv" ] && [ "$(wc -l < "$C/episodes.csv")" -ge 20 ] && break; sleep 0.05; done
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
[ "$rc" -eq 130 ] || fail "an interrupted run exited $rc (expected 130)"
grep -q '"status": "interrupted"' "$C/run.json" || { cat "$C/run.json" >&2; fail "run.json does not say interrupted"; }
[ "$(wc -l < "$C/episodes.csv")" -ge 20 ] || fail "finished episodes lost"
echo "ok: SIGTERM -> exit 130, run.json interrupted, $(($(wc -l < "$C/episodes.csv") - 1)) episode rows kept"
echo "OK: output rules hold"
