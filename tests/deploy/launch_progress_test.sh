# The deployed phase's progress (issue 23): tdswitch-launch under a pseudo-terminal (script -qfc)
# shows a live progress line (episodes done of all, exchanges/s, ETA) before the run ends, and at
# the end the wall time and exchanges/s, which summary.json keeps as wall_time_s and
# exchanges_per_s (the plant's exchanges over its wall time). Without a terminal the lines are
# plain (no carriage return). In lockstep, --cpus auto tries both placements on the running nodes,
# keeps not pinned only when more than 10 % faster, and says so (summary.json: launcher.cpus,
# launcher.placement).
source "$(dirname "$0")/common.sh"
command -v script > /dev/null || fail "script not found (util-linux)"
make_policies hallway
episodes=60  # about 20 s here: long enough for several live lines
cmd="timeout 120 '$TDSWITCH_BIN/tdswitch-launch' hallway-deploy --out '$T/tty' --pace lockstep --run '$RUN_PREFIX-tty' --episodes $episodes --llp '$LLP' --hlp '$HLP'"
timeout 130 script -qfc "$cmd" /dev/null < /dev/null > "$T/tty.out" 2>&1 &
STARTED+=($!)
wait $! || { cat "$T/tty.out"; fail "the launch under a terminal failed"; }
python3 - "$T/tty.out" "$T/tty/summary.json" "$episodes" <<'PY'
import json, re, sys
text = open(sys.argv[1], errors="replace", newline="").read()  # keep the carriage returns
s = json.load(open(sys.argv[2]))
total = int(sys.argv[3])
# A live line: carriage return, clear line, then the deployed phase's progress.
live = re.findall(r"\r\x1b\[Kdeploy hallway-deploy: episode (\d+)/(\d+) \(\d+%\), (\d+) exchanges/s, ETA (\d+) s", text)
assert live, "no live progress line:\n" + text[-2000:]
done = [int(d) for d, _, _, _ in live]
assert all(int(t) == total for _, t, _, _ in live), live[:3]
assert min(done) < total, "the first progress line came only at the end: %s" % done[:5]
assert done == sorted(done), "episodes went backwards: %s" % done
assert all(int(r) > 0 for _, _, r, _ in live), "a zero rate: %s" % live[:3]
m = re.search(r"tdswitch-launch: (\d+) episodes in ([0-9.]+) s, (\d+) exchanges/s", text)
assert m, "no final rate line:\n" + text[-2000:]
assert int(m.group(1)) == total
picked = re.search(r"tdswitch-launch: --cpus auto: (CPU \d+|not pinned) \(measured on episodes 1-(\d+): (\d+) exchanges/s on CPU \d+, (\d+) not pinned\)", text)
assert picked, "auto did not say what it measured and picked"
want = "not pinned" if int(picked.group(4)) > 1.1 * int(picked.group(3)) else picked.group(1)  # kSpreadMargin
assert picked.group(1) == want, "auto kept the slower placement: " + picked.group(0)
assert s["launcher"]["placement"] in picked.group(0) and s["launcher"]["cpus"] == ("not pinned" if want == "not pinned" else want[4:])
wall, rate = s["wall_time_s"], s["exchanges_per_s"]
assert wall > 0 and abs(rate - s["dds"]["steps"] / wall) < 1e-6 * rate, (wall, rate, s["dds"]["steps"])
assert abs(float(m.group(2)) - wall) < 0.06 and abs(int(m.group(3)) - rate) <= 1, (m.groups(), wall, rate)
print("OK: %d live progress lines (first at episode %d of %d), final %s episodes in %s s, %s exchanges/s"
      % (len(live), done[0], total, m.group(1), m.group(2), m.group(3)))
PY
# Not a terminal: plain lines, no carriage returns; the final rate line as well.
timeout 120 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/plain" --pace lockstep --run "$RUN_PREFIX-plain" \
  --episodes 10 --llp "$LLP" --hlp "$HLP" > "$T/plain.out" 2>&1 &
STARTED+=($!)
wait $! || { cat "$T/plain.out"; fail "the launch without a terminal failed"; }
! grep -q $'\r' "$T/plain.out" || fail "a carriage return without a terminal"
grep -Eq "^deploy hallway-deploy: episode 10/10 \(100%\), [0-9]+ exchanges/s, done in" "$T/plain.out" || { cat "$T/plain.out"; fail "no plain final progress line"; }
grep -Eq "^tdswitch-launch: 10 episodes in [0-9.]+ s, [0-9]+ exchanges/s" "$T/plain.out" || fail "no plain rate line"
echo "OK: launch progress"
