# tdswitch-monitor serve against bad requests (tests/monitor/serve_bad_requests.py: bad paths and
# methods, missing or wrong token, a 1 MiB header, a request cut off midway, 200 clients at once)
# and its refusal to bind a non-loopback address without --token. No run needed: the live stream
# serves an empty domain view.
source "$(dirname "$0")/monitor_common.sh"
set +e
"$MON" serve --bind 0.0.0.0 --port 0 > "$T/refuse.out" 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "not a loopback address.*give --token" "$T/refuse.out" || { cat "$T/refuse.out"; fail "serve bound 0.0.0.0 without a token (rc $rc)"; }
echo "OK: refuses: $(cat "$T/refuse.out")"

mkdir -p "$T/runs/one" "$T/elsewhere"
printf 'episode,agent,learning_on,td_mean,td_std,td_count,return,steps,outcome,success,success_ratio,mass,friction,hlp_output,hlp_reward\n1,diana,1,0.1,0.2,3,1,3,timeout,0,0,1,0.1,0,0\n' > "$T/runs/one/episodes.csv"
echo "secret" > "$T/elsewhere/passwd"
echo "secret" > "$T/elsewhere/episodes.csv"
ln -s "$T/elsewhere" "$T/runs/outside"
PORT=$(python3 -c "import socket; s = socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])")
TOKEN=t0k3n-$RANDOM$RANDOM
"$MON" --domain 97 serve --port "$PORT" --token "$TOKEN" --runs "$T/runs" --max-streams 8 > "$T/serve.log" 2>&1 &
SERVE=$!
STARTED+=($SERVE)
for i in $(seq 50); do grep -q "serving http" "$T/serve.log" && break; sleep 0.2; done
grep -q "serving http://127.0.0.1:$PORT/ (token required)" "$T/serve.log" || { cat "$T/serve.log"; fail "serve did not start"; }
timeout 200 /usr/bin/python3 "$(dirname "$0")/../monitor/serve_bad_requests.py" "$PORT" "$TOKEN" 8 one || { tail "$T/serve.log"; fail "bad requests"; }
kill -0 "$SERVE" || fail "serve is gone"
kill -INT "$SERVE"
for i in $(seq 50); do kill -0 "$SERVE" 2>/dev/null || break; sleep 0.2; done
kill -0 "$SERVE" 2>/dev/null && fail "serve did not stop on SIGINT within 10 s"
wait "$SERVE" || fail "serve exited non-zero on SIGINT"
echo "OK: monitor serve bad requests"
