#!/usr/bin/env bash
# `tdswitch export --fll`: a policy file from a short real run exports every entry as FLL of the
# expected shape; bad input is refused with exit code 2 and one line on stderr that names the
# problem. With the argument `fuzzylite` (cli.fll_export_fuzzylite): fuzzylite evaluates every
# exported entry like our inference (fll_check); without fll_check (built without fuzzylite) that
# test exits 77, a skip, never a pass.
mode=${1:-export}
case "$mode" in export|fuzzylite) ;; *) echo "usage: fll_export_test.sh [fuzzylite]" >&2; exit 2 ;; esac
if [ "$mode" = fuzzylite ] && [ -z "${FLL_CHECK:-}" ]; then
  echo "SKIP: fll_check not built (TDSWITCH_WITH_FUZZYLITE=OFF or libfuzzylite-dev missing): FLL not evaluated by fuzzylite"
  exit 77
fi
source "$(dirname "$0")/common.sh"

expect_refusal() {  # expect_refusal "what" "fragment" cmd...
  local what=$1 fragment=$2; shift 2
  local rc=0
  run_t 30 "$@" >"$WORK/out" 2>"$WORK/err" || rc=$?
  [ "$rc" -eq 2 ] || { cat "$WORK/err" >&2; fail "$what: exit code $rc, expected 2"; }
  [ "$(wc -l <"$WORK/err")" -eq 1 ] || { cat "$WORK/err" >&2; fail "$what: stderr is not one line"; }
  grep -qF -- "$fragment" "$WORK/err" || { cat "$WORK/err" >&2; fail "$what: stderr lacks '$fragment'"; }
  [ ! -s "$WORK/out" ] || fail "$what: wrote to stdout"
  echo "ok: $what -> $(cat "$WORK/err")"
}

run_t 120 "$TDSWITCH" run hallway-pretrain --out "$WORK/pre" --episodes 200 --set pretrain.eval_episodes=0 --quiet
POLICY="$WORK/pre/policies/llp.tdp"
[ -s "$POLICY" ] || fail "no policy file from hallway-pretrain"

# The entries, as the refusal without --entry lists them.
rc=0
"$TDSWITCH" export --fll "$POLICY" >/dev/null 2>"$WORK/entries" || rc=$?
[ "$rc" -eq 2 ] || fail "export without --entry of a file with several entries: exit code $rc, expected 2"
ENTRIES=$(sed -n 's/.* entries (\(.*\)): choose one with --entry$/\1/p' "$WORK/entries" | tr -d ',')
[ -n "$ENTRIES" ] || { cat "$WORK/entries" >&2; fail "the refusal does not list the entries"; }
echo "entries: $ENTRIES"

for entry in $ENTRIES; do
  fll="$WORK/$(echo "$entry" | tr / _).fll"
  run_t 30 "$TDSWITCH" export --fll "$POLICY" --entry "$entry" >"$fll"
  head -1 "$fll" | grep -q '^Engine: ' || fail "$entry: the FLL does not start with 'Engine:'"
  [ "$(grep -c '^  rule: if x0 is m' "$fll")" -eq 2401 ] || fail "$entry: expected 2401 rules (4 inputs x 7)"
  [ "$(grep -c '^  lock-range: true$' "$fll")" -eq 4 ] || fail "$entry: expected 4 locked input ranges"
  grep -q '^  defuzzifier: WeightedAverage TakagiSugeno$' "$fll" || fail "$entry: not WeightedAverage TakagiSugeno"
  grep -q '^  conjunction: AlgebraicProduct$' "$fll" || fail "$entry: conjunction is not AlgebraicProduct"
  # Trained weights, not the initial zeros.
  grep -q '^  term: r[0-9]* Constant -\?[1-9]' "$fll" || grep -q '^  term: r[0-9]* Constant -\?0\.[0-9]*[1-9]' "$fll" ||
    fail "$entry: every consequent is 0"
  if [ "$mode" = fuzzylite ]; then
    run_t 60 "$FLL_CHECK" "$POLICY" "$entry" "$fll" || fail "$entry: fuzzylite disagrees with our inference"
    echo "ok: $entry, fuzzylite agrees"
  else
    echo "ok: $entry"
  fi
done
if [ "$mode" = fuzzylite ]; then
  echo "fuzzylite evaluates every exported entry like our inference"
  exit 0
fi

expect_refusal "missing policy file" "cannot open policy file $WORK/none.tdp" "$TDSWITCH" export --fll "$WORK/none.tdp"
head -c 300 /dev/urandom >"$WORK/junk.tdp"
expect_refusal "corrupt policy file" "not a tdswitch policy file" "$TDSWITCH" export --fll "$WORK/junk.tdp"
cp "$POLICY" "$WORK/flipped.tdp"
printf '\xff' | dd of="$WORK/flipped.tdp" bs=1 seek=200 conv=notrunc status=none
expect_refusal "flipped byte" "checksum mismatch" "$TDSWITCH" export --fll "$WORK/flipped.tdp" --entry "${ENTRIES%% *}"
expect_refusal "unknown entry" "no entry 'nobody/actor'; its entries are " "$TDSWITCH" export --fll "$POLICY" --entry nobody/actor
expect_refusal "no --entry" "choose one with --entry" "$TDSWITCH" export --fll "$POLICY"
expect_refusal "no --fll" "--fll is required" "$TDSWITCH" export
echo "all export cases passed"
