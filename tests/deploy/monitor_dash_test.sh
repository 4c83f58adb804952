# tdswitch-monitor dash in an 80x24 tmux pane against a real-time hallway launch of short episodes:
# the screen shows both agents with their switch states and success ratios, and the episode moves
# on between two captures; q quits. Without a terminal, dash prints plain lines (no escapes).
source "$(dirname "$0")/monitor_common.sh"
command -v tmux > /dev/null || fail "tmux is not installed (scripts/quickstart.sh installs it)"
SOCKET="tdswitch-mon-$$"
end_tmux() { tmux -L "$SOCKET" kill-server 2> /dev/null || true; cleanup; }
trap end_tmux EXIT
pretrain hallway
launch_realtime hallway dash 20 hallway.horizon=1

tmux -L "$SOCKET" new-session -d -x 80 -y 24 "$MON --run $RUN --timeout 10 dash; echo dash-exit=\$?; sleep 30"
screen_has() { tmux -L "$SOCKET" capture-pane -p > "$T/screen.txt"; grep -Eq "$1" "$T/screen.txt"; }
agent_row='^(diana|sharon) +(ON|off) +[0-9]+ +[01]\.[0-9]{2} '
for i in $(seq 100); do screen_has "^diana +(ON|off) +[0-9]+ +[01]\.[0-9]{2} " && screen_has "^sharon +(ON|off) +[0-9]+ " && break; sleep 0.2; done
cat "$T/screen.txt"
[ "$(grep -Ec "$agent_row" "$T/screen.txt")" -eq 2 ] || fail "dash: no row with switch state and success ratio for both agents"
[ "$(awk 'length > 80' "$T/screen.txt" | wc -l)" -eq 0 ] || fail "dash: lines wider than 80 columns"
grep -Eq "^plant +plant +[0-9]+ +10\.0 ms" "$T/screen.txt" || fail "dash: no plant loop timing"
episode() { sed -n 's/.*run [^ ]*  episode \([0-9]*\).*/\1/p' "$T/screen.txt" | head -n 1; }
first=$(episode)
sleep 3
screen_has "." || true
cat "$T/screen.txt"
second=$(episode)
[ -n "$first" ] && [ -n "$second" ] && [ "$second" -gt "$first" ] || fail "dash: the episode did not move on ($first -> $second)"
tmux -L "$SOCKET" send-keys q
for i in $(seq 25); do screen_has "dash-exit=0" && break; sleep 0.2; done
screen_has "dash-exit=0" || { cat "$T/screen.txt"; fail "dash: q did not quit with exit 0"; }

# Not a terminal: plain lines, no escape sequences, the agents in them.
timeout --foreground --preserve-status -s INT 3 "$MON" --run "$RUN" dash > "$T/plain.out" || fail "plain dash failed"
grep -q $'\x1b' "$T/plain.out" && fail "plain dash wrote escape sequences"
grep -Eq "$agent_row" "$T/plain.out" || fail "plain dash: no agent rows"
echo "OK: dash episode $first -> $second"
