# tdswitch-controller-fastdds takes every flag tdswitch-controller --help lists; what it cannot
# honour (--secure, --dds-config) it refuses by name with exit 2 before anything runs; --wrong-qos
# (a test aid) is not in --help. Skipped (77) where the Fast DDS controller is not built.
source "$(dirname "$0")/common.sh"
FASTDDS="$TDSWITCH_BIN/tdswitch-controller-fastdds"
[ -x "$FASTDDS" ] || { echo "SKIP: tdswitch-controller-fastdds not built (no Fast DDS)"; exit 77; }
flags() { "$1" --help | grep -oE '^ +(-[a-z],)?--[a-z-]+' | sed -E 's/^ +(-[a-z],)?//' | sort -u; }
flags "$TDSWITCH_BIN/tdswitch-controller" > "$T/cyclone.txt"
flags "$FASTDDS" > "$T/fastdds.txt"
[ "$(wc -l < "$T/cyclone.txt")" -ge 15 ] || fail "could not read tdswitch-controller's flags"
missing=$(comm -23 "$T/cyclone.txt" "$T/fastdds.txt")
[ -z "$missing" ] || fail "tdswitch-controller-fastdds lacks: $missing"
grep -q -- '--wrong-qos' "$T/fastdds.txt" && fail "--wrong-qos (a test aid) is in --help"
touch "$T/llp.tdp"
refused() {  # $1: the flag named in the message; the rest: the arguments
  local flag=$1
  shift
  set +e
  timeout 20 "$FASTDDS" hallway-deploy --agent sharon --llp "$T/llp.tdp" --out "$T/o" --run "$RUN_PREFIX" "$@" > "$T/out.txt" 2>&1
  local rc=$?
  set -e
  [ "$rc" = 2 ] || { cat "$T/out.txt" >&2; fail "$* : exit $rc, not 2"; }
  grep -q -- "$flag" "$T/out.txt" || { cat "$T/out.txt" >&2; fail "$*: the message does not name $flag"; }
  echo "refused, exit 2: $(head -n 1 "$T/out.txt")"
}
refused --secure --secure "$T"
refused --dds-config --dds-config "$T/llp.tdp"
refused --wrong-qos --wrong-qos lifespan
echo "OK: every flag of tdswitch-controller is accepted; --secure and --dds-config are refused by name"
