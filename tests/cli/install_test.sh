# cli.install (issue 37): `cmake --install BUILD --prefix P` into a temporary prefix; every installed
# executable answers --version with the project's version and the sources' commit; the
# configurations are under P/share/tdswitch/configs; and one tiny installed `tdswitch run --plot`
# works, drawing with the installed tdswitch-plot (the executables find their siblings beside them).
# Environment: TDSWITCH (the built tdswitch, for common.sh), BUILD_DIR, CMAKE, SOURCE_DIR, VERSION.
source "$(dirname "$0")/common.sh"
: "${BUILD_DIR:?}" "${CMAKE:?}" "${SOURCE_DIR:?}" "${VERSION:?}"
P="$WORK/prefix"
run_t 120 "$CMAKE" --install "$BUILD_DIR" --prefix "$P" > "$WORK/install.log" \
  || { cat "$WORK/install.log" >&2; fail "cmake --install failed"; }

# The commit the executables must name: the one the build recorded (build/bin/tdswitch_version.py,
# written with source_commit.cpp), "-dirty" when the tree was dirty then; a commit of the sources.
commit=$(sed -n 's/^COMMIT = "\(.*\)"$/\1/p' "$BUILD_DIR/bin/tdswitch_version.py")
[ -n "$commit" ] || fail "no COMMIT in $BUILD_DIR/bin/tdswitch_version.py"
if git -C "$SOURCE_DIR" rev-parse --git-dir > /dev/null 2>&1; then
  git -C "$SOURCE_DIR" cat-file -e "${commit%-dirty}^{commit}" 2>/dev/null \
    || fail "the build names commit '$commit', which is not a commit of $SOURCE_DIR"
fi
programs=(tdswitch tdswitch-launch tdswitch-plant tdswitch-controller tdswitch-switch tdswitch-monitor
          tdswitch-certs tdswitch-plot tdswitch-plot-fig7 tdswitch-plot-report tdswitch-plot-segments tdswitch-bootstrap)
# Built only where Fast DDS is installed: then it must be installed too.
[ -x "$BUILD_DIR/bin/tdswitch-controller-fastdds" ] && programs+=(tdswitch-controller-fastdds)
for program in "${programs[@]}"; do
  [ -x "$P/bin/$program" ] || fail "$program is not installed in $P/bin (install log: $(tr '\n' ' ' < "$WORK/install.log"))"
  out=$(run_t 30 "$P/bin/$program" --version 2>"$WORK/err") || { cat "$WORK/err" >&2; fail "$program --version failed"; }
  [ "$out" = "$program $VERSION (commit $commit)" ] \
    || fail "$program --version printed '$out', expected '$program $VERSION (commit $commit)'"
  echo "ok: $out"
done

for config in "$SOURCE_DIR"/configs/*.yaml; do
  cmp "$config" "$P/share/tdswitch/configs/$(basename "$config")" \
    || fail "configs/$(basename "$config") is not installed as share/tdswitch/configs/$(basename "$config")"
done
echo "ok: configs in $P/share/tdswitch/configs: $(cd "$P/share/tdswitch/configs" && echo *)"

# The installed tdswitch, run from elsewhere: its plot comes from the installed tdswitch-plot.
out="$WORK/run"
(cd "$WORK" && run_t 120 "$P/bin/tdswitch" run hallway-pretrain --episodes 20 --set pretrain.eval_episodes=0 --quiet \
   --plot --out "$out") || fail "the installed tdswitch run failed"
grep -q '"status": "complete"' "$out/run.json" || fail "run.json does not say complete"
[ "$(($(wc -l < "$out/episodes.csv") - 1))" -ge 20 ] || fail "episodes.csv holds fewer than 20 episodes"
[ -s "$out/plot.png" ] || fail "the installed run drew no plot.png"
echo "ok: installed tdswitch run hallway-pretrain --episodes 20 --plot: run.json complete, $(($(wc -l < "$out/episodes.csv") - 1)) rows in episodes.csv, plot.png"
