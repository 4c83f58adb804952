#!/usr/bin/env bash
# Bad input: each case must exit non-zero with exactly one line on stderr that names the problem.
source "$(dirname "$0")/common.sh"

expect_error() {  # expect_error "what" "fragment" cmd...
  local what=$1 fragment=$2; shift 2
  local err="$WORK/err" rc=0
  run_t 60 "$@" >"$WORK/out" 2>"$err" || rc=$?
  [ "$rc" -ne 0 ] || fail "$what: exit code 0"
  [ "$rc" -ne 124 ] || fail "$what: timed out"
  [ "$(wc -l <"$err")" -eq 1 ] || { cat "$err" >&2; fail "$what: stderr is not one line"; }
  grep -qF -- "$fragment" "$err" || { cat "$err" >&2; fail "$what: stderr lacks '$fragment'"; }
  echo "ok: $what -> $(cat "$err")"
}

OUT="$WORK/out-dir"
expect_error "unknown experiment" "unknown experiment 'hallway-nope'" "$TDSWITCH" run hallway-nope --out "$OUT"
expect_error "unknown config key" "unknown key 'llp.alpah'" "$TDSWITCH" run hallway-pretrain --out "$OUT" --set llp.alpah=0.1
expect_error "out-of-range value" "key 'llp.gamma': value '1.5'" "$TDSWITCH" run hallway-pretrain --out "$OUT" --set llp.gamma=1.5
expect_error "non-numeric value" "key 'llp.alpha': value 'fast'" "$TDSWITCH" run hallway-pretrain --out "$OUT" --set llp.alpha=fast
expect_error "bad choice" "one of learned|off|on" "$TDSWITCH" run hallway-deploy --out "$OUT" --set switch.mode=sometimes
expect_error "not key=value" "not of the form key=value" "$TDSWITCH" run hallway-pretrain --out "$OUT" --set llp.alpha
expect_error "negative episodes" "key 'pretrain.episodes': value '-3'" "$TDSWITCH" run hallway-pretrain --out "$OUT" --episodes -3

printf 'llp:\n  alpha: 0.2\n  betta: 0.1\n' >"$WORK/bad-key.yaml"
expect_error "unknown key in YAML" "unknown key 'llp.betta'" "$TDSWITCH" run hallway-pretrain --out "$OUT" --config "$WORK/bad-key.yaml"
printf 'llp:\n  gamma: [1, 2\n' >"$WORK/bad.yaml"
expect_error "invalid YAML" "not valid YAML" "$TDSWITCH" run hallway-pretrain --out "$OUT" --config "$WORK/bad.yaml"
expect_error "missing config file" "cannot read file" "$TDSWITCH" run hallway-pretrain --out "$OUT" --config "$WORK/none.yaml"

expect_error "missing policy file" "cannot open policy file" "$TDSWITCH" run hallway-deploy --out "$OUT" --llp "$WORK/none.tdp" --quiet
[ ! -e "$OUT" ] || fail "a refused run created its output folder"
head -c 300 /dev/urandom >"$WORK/junk.tdp"
expect_error "corrupt policy file" "not a tdswitch policy file" "$TDSWITCH" run hallway-deploy --out "$OUT" --llp "$WORK/junk.tdp" --quiet

# A real policy file, then damaged copies of it.
run_t 120 "$TDSWITCH" run hallway-pretrain --out "$WORK/good" --episodes 20 --set pretrain.eval_episodes=0 --quiet
GOOD="$WORK/good/policies/llp.tdp"
cp "$GOOD" "$WORK/flipped.tdp"
printf '\xff' | dd of="$WORK/flipped.tdp" bs=1 seek=200 conv=notrunc status=none
expect_error "flipped byte" "checksum mismatch" "$TDSWITCH" run hallway-deploy --out "$OUT" --llp "$WORK/flipped.tdp" --quiet
head -c 1000 "$GOOD" >"$WORK/truncated.tdp"
expect_error "truncated policy file" "truncated" "$TDSWITCH" run hallway-deploy --out "$OUT" --llp "$WORK/truncated.tdp" --quiet
expect_error "mismatched policy file" "the configuration expects" "$TDSWITCH" run hallway-deploy --out "$OUT" --llp "$GOOD" --set hallway.mfs=5 --quiet
expect_error "LLP given as HLP" "expected 'hlp/hallway'" "$TDSWITCH" run hallway-deploy --out "$OUT" --llp "$GOOD" --hlp "$GOOD" --quiet

# The territory's environment and geometry are range-checked too.
expect_error "territory speed out of range" "key 'territory.v_invader': value '2'" "$TDSWITCH" run territory-pretrain --out "$OUT" --set territory.v_invader=2
expect_error "territory L out of range" "key 'territory.l_defender': value '0.1'" "$TDSWITCH" run territory-pretrain --out "$OUT" --set territory.l_defender=0.1
expect_error "territory radius non-positive" "key 'territory.capture_radius': value '0'" "$TDSWITCH" run territory-pretrain --out "$OUT" --set territory.capture_radius=0
expect_error "territory speed range inverted" "env.speed_min (1.2) exceeds env.speed_max (0.8)" "$TDSWITCH" run territory-switch-train --out "$OUT" --set env.speed_min=1.2 --set env.speed_max=0.8
expect_error "hallway schedule on the territory" "'hard' is a schedule of the hallway" "$TDSWITCH" run territory-deploy --out "$OUT" --set env.schedule=hard --episodes 1
expect_error "hallway LLP for the territory" "expected 'llp/territory'" "$TDSWITCH" run territory-deploy --out "$OUT" --llp "$GOOD"

# Unwritable output folder: a path below a regular file (root can write anywhere else).
touch "$WORK/a-file"
expect_error "unwritable output folder" "cannot create output folder" "$TDSWITCH" run hallway-pretrain --out "$WORK/a-file/sub" --episodes 1

# Messages that used to be wrong or unbounded: each names the key, file or value, on one line.
expect_error "unknown command" "unknown command 'replay' (known: run, evaluate, reproduce, config, export, sweep)" "$TDSWITCH" replay
printf 'llp:\n  alpha: 0.4\n  alpha: 0.3\n' >"$WORK/dup.yaml"
expect_error "duplicate YAML key" "key 'llp.alpha' is given twice" "$TDSWITCH" run hallway-pretrain --out "$OUT" --config "$WORK/dup.yaml"
printf '[1, 2]: 3\n' >"$WORK/list-key.yaml"
expect_error "YAML key that is not a name" "config ($WORK/list-key.yaml): a key under 'top level' is not a name" "$TDSWITCH" run hallway-pretrain --out "$OUT" --config "$WORK/list-key.yaml"
long=$(head -c 100000 /dev/zero | tr '\0' 'x')
expect_error "a 100 kB value is cut" "(100000 characters)" "$TDSWITCH" run hallway-pretrain --out "$OUT" --set "llp.alpha=$long"
[ "$(wc -c <"$WORK/err")" -lt 400 ] || fail "the error line quotes the whole value"
expect_error "step count overflow" "keys 'hallway.horizon' and 'hallway.dt'" "$TDSWITCH" run hallway-pretrain --out "$OUT" --set hallway.dt=1e-8
expect_error "empty --llp" "--llp: an empty path" "$TDSWITCH" run hallway-deploy --out "$OUT" --llp ""
expect_error "--llp a directory" "is a directory, not a policy file" "$TDSWITCH" run hallway-deploy --out "$OUT" --llp "$WORK"
expect_error "--llp a device" "is not a regular file" "$TDSWITCH" run hallway-deploy --out "$OUT" --llp /dev/zero
# --variant NAME=FILE (the cross-LLP protocol's learned-switch variants): the message names the argument.
TD="$(dirname "$0")/../../configs/td-switch.yaml"
ev=("$TDSWITCH" evaluate --out "$OUT" --pretrain-seeds 1 --quiet)
expect_error "--variant without =" "--variant 'td': not of the form NAME=FILE" "${ev[@]}" --variant td
expect_error "--variant empty name" "--variant '=$TD': the name before '=' is empty" "${ev[@]}" --variant "=$TD"
expect_error "--variant name twice" "--variant 'td=$TD': the name 'td' is given twice" "${ev[@]}" --variant "td=$TD" --variant "td=$TD"
expect_error "--variant missing file" "--variant 'td=$WORK/none.yaml': cannot read file '$WORK/none.yaml'" "${ev[@]}" --variant "td=$WORK/none.yaml"
expect_error "--variant bad key" "--variant 'td=$WORK/bad-key.yaml': config: unknown key 'llp.betta'" \
  "${ev[@]}" --variant "td=$WORK/bad-key.yaml"
expect_error "--variant invalid YAML" "--variant 'td=$WORK/bad.yaml': config ($WORK/bad.yaml): not valid YAML" \
  "${ev[@]}" --variant "td=$WORK/bad.yaml"
expect_error "--variant without learned" "--variant needs mode 'learned'" "${ev[@]}" --variant "td=$TD" --modes off,on
expect_error "--variant without --pretrain-seeds" "--variant trains its own switches" \
  "$TDSWITCH" evaluate --out "$OUT" --llp "$GOOD" --variant "td=$TD"
[ ! -e "$OUT" ] || fail "a refused run created its output folder"

# Nothing already written is lost: the good policy file is untouched by all of the above.
cmp -s "$GOOD" "$WORK/good/policies/llp.tdp" || fail "the good policy file changed"
echo "all bad-input cases refused"
