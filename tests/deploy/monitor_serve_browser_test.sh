# tdswitch-monitor serve in a real browser (headless Chromium driven by selenium,
# tests/monitor/serve_browser.py): serve starts before a lockstep hallway run with changes; during
# the run the page lists its participants and the TD std pane grows; at the end the page's series
# equal episodes.csv value for value; the run opens again as a recorded one from --runs with as many
# "on" episodes in its switch pane as the CSV; a malformed episodes.csv shows its line and the
# other runs still open. Screenshots into $SHOTS. Skipped (77) only without chromium/chromedriver.
source "$(dirname "$0")/monitor_common.sh"
for exe in /usr/bin/chromium /usr/bin/chromedriver; do
  [ -x "$exe" ] || { echo "SKIP: $exe not installed (scripts/quickstart.sh test installs chromium chromium-driver)"; exit 77; }
done
/usr/bin/python3 -c "import selenium" 2>/dev/null || { echo "SKIP: no python3-selenium for /usr/bin/python3"; exit 77; }
DRIVER="$(dirname "$0")/../monitor/serve_browser.py"
SHOTS=${SHOTS:-$T/shots}
mkdir -p "$SHOTS" "$T/runs"
# An LLP that reaches the goal now and then (the success pane is not flat at 0).
timeout 120 "$TDSWITCH_BIN/tdswitch" run hallway-pretrain --out "$T/pre-hallway" --episodes 1500 --quiet
LLP="$T/pre-hallway/policies/llp.tdp"
RUN="$RUN_PREFIX-serve"
PORT=$(/usr/bin/python3 -c "import socket; s = socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])")
"$MON" serve --port "$PORT" --run "$RUN" --runs "$T/runs" > "$T/serve.log" 2>&1 &
STARTED+=($!)
SERVE=$!
for i in $(seq 50); do grep -q "serving http" "$T/serve.log" && break; sleep 0.2; done
grep -q "serving http://127.0.0.1:$PORT/" "$T/serve.log" || { cat "$T/serve.log"; fail "serve did not start"; }

# A lockstep run with a change every 60 episodes; the threshold switch (set low) turns learning on after them.
OUT="$T/runs/live"
( timeout 400 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$OUT" --pace lockstep --run "$RUN" --episodes 240 \
    --llp "$LLP" --set switch.mode=threshold --set switch.threshold=0.0025 --set env.schedule=random --set env.change_every=60 --set hallway.horizon=5 \
    --quiet > "$T/launch.log" 2>&1; echo $? > "$T/launch.rc"; touch "$T/launch.done" ) &
STARTED+=($!)
/usr/bin/python3 "$DRIVER" live "http://127.0.0.1:$PORT/" "$RUN" "$OUT/episodes.csv" "$T/launch.done" "$SHOTS/live.png" \
  || { tail -n 5 "$T/launch.log" "$T/serve.log"; fail "the live page"; }
[ "$(cat "$T/launch.rc")" = 0 ] || { tail -n 5 "$T/launch.log"; fail "the launch failed"; }

/usr/bin/python3 "$DRIVER" recorded "http://127.0.0.1:$PORT/" live "$OUT/episodes.csv" "$SHOTS/recorded.png" || fail "the recorded run"

mkdir -p "$T/runs/broken"
{ head -n 2 "$OUT/episodes.csv"; head -n 3 "$OUT/episodes.csv" | tail -n 1 | sed 's/^\([0-9]*\),\([a-z]*\),\([01]\),[^,]*,/\1,\2,\3,not-a-number,/'; } > "$T/runs/broken/episodes.csv"
/usr/bin/python3 "$DRIVER" malformed "http://127.0.0.1:$PORT/" broken live || fail "the malformed run"
kill -0 "$SERVE" || fail "serve is gone"
echo "screenshots: $SHOTS/live.png $SHOTS/recorded.png"
echo "OK: monitor serve in headless Chromium"
