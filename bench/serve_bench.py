#!/usr/bin/python3
"""What `tdswitch-monitor serve` costs and how fast it opens a long run (a bench, not a test).

  /usr/bin/python3 bench/serve_bench.py [--build build] [--pairs 2] [--seconds 30] [--out FILE]

1. serve's CPU (utime + stime from /proc, as a share of one core) during a 100 Hz real-time
   hallway run, with one live stream attached (an SSE client reading every batch, as a page does).
2. The plant's lateness p99 (summary.json, realtime.lateness_p99_us) in real-time runs with and
   without serve attached, alternated run by run on the same machine (--pairs pairs).
3. The open time of a recorded run of 80,000 episodes x 2 agents in headless Chromium (from
   choosing it to its panes drawn; decimated first, tests/monitor/serve_browser.py open_time). The
   run is made up (random TD statistics, a change every 200 episodes, switch on after each): a
   real 80,000-episode switch training takes hours on this machine, and the open time depends only
   on the file's size.
Prints a JSON report (and writes it to --out).
"""
import argparse
import json
import os
import pathlib
import random
import socket
import subprocess
import sys
import tempfile
import threading
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def cpu_seconds(pid):
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def start_serve(bin_dir, args, log):
    port = free_port()
    p = subprocess.Popen([str(bin_dir / "tdswitch-monitor"), "serve", "--port", str(port)] + args,
                         stdout=open(log, "w"), stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 20
    while "serving http" not in open(log).read():
        if time.monotonic() > deadline or p.poll() is not None:
            p.kill()
            sys.exit("serve did not start: " + open(log).read())
        time.sleep(0.1)
    return p, port


def stream_reader(port, stop, counts):
    """An SSE client reading /api/live until `stop` is set."""
    s = socket.create_connection(("127.0.0.1", port), timeout=2)
    s.sendall(b"GET /api/live HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
    while not stop.is_set():
        try:
            data = s.recv(65536)
        except socket.timeout:
            continue
        if not data:
            break
        counts["bytes"] += len(data)
        counts["batches"] += data.count(b"event: batch")
    s.close()


def realtime_run(bin_dir, tmp, llp, tag, seconds, with_serve):
    run = f"sb{os.getpid()}{tag}"
    out = tmp / ("rt-" + tag)
    episodes = max(2, int(seconds / 2))  # hallway.horizon=2: 200 ticks at most per episode
    serve = stream = None
    stop, counts = threading.Event(), {"bytes": 0, "batches": 0}
    if with_serve:
        serve, port = start_serve(bin_dir, ["--run", run], tmp / f"serve-{tag}.log")
        stream = threading.Thread(target=stream_reader, args=(port, stop, counts))
        stream.start()
    env = {k: v for k, v in os.environ.items() if k != "CYCLONEDDS_URI"}
    launch = subprocess.Popen([str(bin_dir / "tdswitch-launch"), "hallway-deploy", "--out", str(out), "--pace", "realtime",
                               "--episodes", str(episodes), "--set", "hallway.horizon=2", "--set", "switch.mode=threshold",
                               "--llp", llp, "--run", run, "--quiet"], env=env)
    cpu0, t0 = (cpu_seconds(serve.pid) if serve else 0), time.monotonic()
    rc = launch.wait(timeout=600)
    cpu1, t1 = (cpu_seconds(serve.pid) if serve else 0), time.monotonic()
    if serve:
        stop.set()
        stream.join(5)
        serve.terminate()
        serve.wait(10)
    if rc != 0:
        sys.exit(f"launch {tag} failed: {rc}")
    r = json.loads((out / "summary.json").read_text())["realtime"]
    result = {"with_serve": with_serve, "wall_s": round(t1 - t0, 1), "ticks": r["ticks"],
              "lateness_p99_us": r["lateness_p99_us"], "lateness_median_us": r["lateness_median_us"],
              "deadline_misses": r["deadline_misses"], "missed_periods": r["missed_periods"]}
    if with_serve:
        result["serve_cpu_percent_of_one_core"] = round(100 * (cpu1 - cpu0) / (t1 - t0), 2)
        result["stream_batches"] = counts["batches"]
        result["stream_batches_per_s"] = round(counts["batches"] / (t1 - t0), 2)
    return result


def make_long_run(folder, episodes=80000):
    folder.mkdir(parents=True, exist_ok=True)
    rng = random.Random(1)
    with open(folder / "episodes.csv", "w") as f:
        f.write("episode,agent,learning_on,td_mean,td_std,td_count,return,steps,outcome,success,success_ratio,"
                "mass,friction,hlp_output,hlp_reward\n")
        for e in range(1, episodes + 1):
            k = (e - 1) // 200
            mass, friction = 0.1 + (k * 0.37) % 2.9, 0.01 + (k * 0.13) % 0.49
            on = 1 if (e - 1) % 200 < 20 else 0
            for agent in ("diana", "sharon"):
                f.write("%d,%s,%d,%.9g,%.9g,3000,1,3000,success,1,%.9g,%.9g,%.9g,0,0\n" % (
                    e, agent, on, rng.gauss(0, 0.001), abs(rng.gauss(0.05, 0.02)) * (3 if on else 1),
                    min(1.0, 0.5 + rng.random() / 2), mass, friction))


def open_times(bin_dir, tmp, repeats):
    make_long_run(tmp / "runs" / "switch-train-80k")
    serve, port = start_serve(bin_dir, ["--runs", str(tmp / "runs")], tmp / "serve-open.log")
    times, zooms = [], []
    try:
        for _ in range(repeats):
            out = subprocess.run(["/usr/bin/python3", str(ROOT / "tests/monitor/serve_browser.py"), "open_time",
                                  f"http://127.0.0.1:{port}/", "switch-train-80k"], capture_output=True, text=True, timeout=300)
            print(out.stdout.strip(), out.stderr.strip()[-300:], file=sys.stderr)
            times.append(float(out.stdout.split(": ")[1].split(" s")[0]))
            zooms.append(float(out.stdout.split("zoom to episodes 40001-40500: ")[1].split(" s")[0]))
    finally:
        serve.terminate()
        serve.wait(10)
    return {"episodes": 80000, "rows": 160000, "csv_mb": round((tmp / "runs/switch-train-80k/episodes.csv").stat().st_size / 1e6, 1),
            "open_s": times, "zoom_to_full_resolution_s": zooms}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--pairs", type=int, default=2)
    ap.add_argument("--seconds", type=int, default=30)
    ap.add_argument("--out")
    a = ap.parse_args()
    bin_dir = (ROOT / a.build / "bin").resolve()
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="serve-bench-"))
    env = {k: v for k, v in os.environ.items() if k != "CYCLONEDDS_URI"}
    subprocess.run([str(bin_dir / "tdswitch"), "run", "hallway-pretrain", "--out", str(tmp / "pre"), "--episodes", "300",
                    "--quiet"], check=True, env=env, timeout=300)
    llp = str(tmp / "pre/policies/llp.tdp")
    runs = []
    for i in range(a.pairs):  # alternated: without, with, without, with ...
        runs.append(realtime_run(bin_dir, tmp, llp, f"{i}a", a.seconds, False))
        runs.append(realtime_run(bin_dir, tmp, llp, f"{i}b", a.seconds, True))
        print(json.dumps(runs[-2:]), file=sys.stderr)
    report = {"host": {"name": socket.gethostname(), "cpus": os.cpu_count(), "load_1min_at_end": None},
              "realtime_100hz": runs, "open_80k": open_times(bin_dir, tmp, 3)}
    report["host"]["load_1min_at_end"] = os.getloadavg()[0]
    text = json.dumps(report, indent=2)
    print(text)
    if a.out:
        pathlib.Path(a.out).write_text(text + "\n")


if __name__ == "__main__":
    main()
