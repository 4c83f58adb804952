#!/usr/bin/env python3
"""The benchmark suite (issue 7): one command, a table on stdout and bench/results.json.

  python3 bench/run_bench.py [--build build] [--out FILE] [--quick] [--realtime-only]

Measured in one run on this machine, each against its baseline:
  1. one FACL inference of the 4-input, 7-MF, 2401-rule Takagi-Sugeno system: our sparse inference,
     our dense reference and fuzzylite on the same system (facl_bench, medians of repetitions), and
     our full learning step (inference, TD, both updates);
  2. in-process agent-steps per second of hallway-pretrain and territory-pretrain (summary.json);
  3. lockstep DDS: plant exchanges per second of hallway-deploy against ddsperf ping/pong round trips
     per second with the same loopback config (listener and waitset delivery, not pinned and on the
     launch's CPU), alternated pair by pair; the per-exchange breakdown (wall and CPU time, context
     switches, datagrams) in three placements; the same launch with --secure (DDS Security:
     authentication, encryption, access control; identities from tdswitch-certs); and the synthetic
     lockstep with 1, 2, 4 and 8 controllers (lockstep_scaling);
  4. lockstep placements: 300-episode launches with --cpus auto (its trial included), the last
     CPU and none, alternated, 3 rounds;
  4b. the Python package (bench/python_bench.py, run by /usr/bin/python3 or $TDSWITCH_PYTHON):
     agent-steps/s of the Python dict loop and the batched loop against the C++ loop, tdswitch.run
     from Python against the executable (--python-only: these rows alone);
  5. real time: the plant's lateness and command round trip at 100 Hz (hallway) and 10 Hz
     (territory), against cyclictest's wake-up latency at the same period on the same CPU, run
     alongside for the whole launch, and the hallway's command round trip again with --secure.
--quick measures only the ratios (FACL against fuzzylite, lockstep against ddsperf, real time
against cyclictest), in about 80 s; ctest runs it as bench.quick. Nothing here is judged: the
numbers go to docs/results/speed.md and the README's performance line.
"""
import argparse
import json
import os
import platform
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests" / "deploy"))
import machine_baseline  # noqa: E402  (the timing tests' reading of cyclictest)
# The nodes' embedded loopback config, for ddsperf (docs/middleware-notes.md 3).
LOOPBACK = ('<CycloneDDS><Domain Id="any"><General><Interfaces><NetworkInterface name="lo" priority="default" '
            'multicast="false"/></Interfaces><AllowMulticast>false</AllowMulticast><DontRoute>true</DontRoute>'
            '</General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>32'
            '</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>')


def run(cmd, timeout, env=None, **kw):
    try:
        return subprocess.run(cmd, check=True, timeout=timeout, env=env, capture_output=True, text=True, **kw)
    except subprocess.CalledProcessError as e:
        sys.exit("bench: %s failed (exit %d): %s" % (cmd[0], e.returncode, (e.stderr or "").strip()[-500:]))
    except subprocess.TimeoutExpired:
        sys.exit("bench: %s took longer than %d s" % (cmd[0], timeout))


def machine():
    model = ""
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            model = line.split(":", 1)[1].strip()
            break
    load = os.getloadavg()[0]
    return {"cpu": model, "cpus": os.cpu_count(), "kernel": platform.release(), "load_1min_at_start": round(load, 2),
            "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}


def facl(bin_dir, tmp, repetitions):
    out = tmp / "facl.json"
    run([str(bin_dir / "facl_bench"), "--benchmark_filter=Inference|FaclStep", "--benchmark_repetitions=%d" % repetitions,
         "--benchmark_report_aggregates_only=true", "--benchmark_format=json", "--benchmark_out=" + str(out)], 900)
    medians = {}
    for b in json.loads(out.read_text())["benchmarks"]:
        if b.get("aggregate_name") == "median":
            scale = {"ns": 1, "us": 1e3, "ms": 1e6}[b["time_unit"]]
            medians[b["run_name"]] = b["cpu_time"] * scale
    r = {"sparse_ns": medians.get("BM_SparseInference"), "dense_ns": medians.get("BM_DenseInference"),
         "fuzzylite_ns": medians.get("BM_FuzzyliteInference"), "step_learning_ns": medians.get("BM_FaclStepLearning"),
         "step_greedy_ns": medians.get("BM_FaclStepGreedy"),
         "step_learning_territory_ns": medians.get("BM_FaclStepLearningTerritory"), "repetitions": repetitions}
    if r["sparse_ns"]:
        r["dense_over_sparse"] = r["dense_ns"] / r["sparse_ns"] if r["dense_ns"] else None
        r["fuzzylite_over_sparse"] = r["fuzzylite_ns"] / r["sparse_ns"] if r["fuzzylite_ns"] else None
    return r


def in_process(bin_dir, tmp, quick):
    r = {}
    for game, episodes in (("hallway", 5000 if quick else 20000), ("territory", 2000 if quick else 5000)):
        out = tmp / ("inproc-" + game)  # not pre-GAME: policies() pretrains there, and a second run into it is refused
        run([str(bin_dir / "tdswitch"), "run", game + "-pretrain", "--out", str(out), "--episodes", str(episodes),
             "--quiet", "--set", "pretrain.checkpoint_every=0"], 900)
        s = json.loads((out / "summary.json").read_text())
        r[game] = {"episodes": episodes, "agent_steps_per_s": s["agent_steps_per_s"], "wall_time_s": s["wall_time_s"]}
    return r


def policies(bin_dir, tmp, game):
    pre, st = tmp / ("pre-" + game), tmp / ("st-" + game)
    if not (pre / "policies" / "llp.tdp").exists():
        run([str(bin_dir / "tdswitch"), "run", game + "-pretrain", "--out", str(pre), "--episodes", "300", "--quiet"], 600)
    run([str(bin_dir / "tdswitch"), "run", game + "-switch-train", "--out", str(st), "--episodes", "100", "--llp",
         str(pre / "policies" / "llp.tdp"), "--set", "switch_train.validate_every=0", "--quiet"], 600)
    return str(pre / "policies" / "llp.tdp"), str(st / "policies" / "hlp.tdp")


def pin_to(cpu):
    return (lambda: os.sched_setaffinity(0, {cpu})) if cpu is not None else None


def ddsperf_round_trips(mode, cpu=None):
    """Round trips/s of ddsperf ping/pong with the nodes' loopback config: the median of the per-second
    cnt lines. mode "listener" (ddsperf's default delivery) or "waitset", with the issue's command lines;
    cpu: both processes on that CPU (the placement of a default lockstep launch), else not pinned."""
    env = dict(os.environ, CYCLONEDDS_URI=LOOPBACK)
    pong_cmd = ["ddsperf", "-D9", "pong"] + (["waitset"] if mode == "waitset" else [])
    ping_cmd = ["ddsperf", "-D7", "ping", "waitset"] if mode == "waitset" else ["ddsperf", "-D6", "ping", "size", "64"]
    pong = subprocess.Popen(pong_cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            preexec_fn=pin_to(cpu))
    try:
        time.sleep(0.5)
        ping = run(ping_cmd, 30, env=env, preexec_fn=pin_to(cpu))
    finally:
        pong.kill()
        pong.wait()
    counts = sorted(int(c) for c in re.findall(r"cnt (\d+)", ping.stdout))
    return float(counts[len(counts) // 2]) if counts else 0.0


def udp_out_datagrams():
    rows = [line.split() for line in Path("/proc/net/snmp").read_text().splitlines() if line.startswith("Udp:")]
    return int(rows[1][rows[0].index("OutDatagrams")])


def launch_lockstep(bin_dir, tmp, name, llp, hlp, episodes, extra):
    """One lockstep hallway-deploy: exchanges/s and, per exchange, the CPU time and context switches of
    every node (the launcher waits for its nodes, so they count as this process's children) and UDP
    datagrams sent on this host."""
    out = tmp / ("lockstep-" + name)
    shutil.rmtree(out, ignore_errors=True)
    env = {k: v for k, v in os.environ.items() if k != "CYCLONEDDS_URI"}
    before, udp = resource.getrusage(resource.RUSAGE_CHILDREN), udp_out_datagrams()
    run([str(bin_dir / "tdswitch-launch"), "hallway-deploy", "--out", str(out), "--episodes", str(episodes), "--pace",
         "lockstep", "--llp", llp, "--hlp", hlp, "--run", "bench%d%s" % (os.getpid(), name), "--quiet"] + extra,
        600, env=env)
    after, udp = resource.getrusage(resource.RUSAGE_CHILDREN), udp_out_datagrams() - udp
    s = json.loads((out / "summary.json").read_text())
    n = s["dds"]["steps"]
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    switches = (after.ru_nvcsw + after.ru_nivcsw) - (before.ru_nvcsw + before.ru_nivcsw)
    return {"exchanges_per_s": n / s["wall_time_s"], "agent_steps_per_s": s["agent_steps_per_s"],
            "us_per_exchange": s["wall_time_s"] / n * 1e6, "cpu_us_per_exchange": cpu / n * 1e6,
            "context_switches_per_exchange": switches / n, "datagrams_per_exchange": udp / n}


def certs(bin_dir, tmp):
    """The identities of a secure run (tdswitch-certs), made once per bench run."""
    d = tmp / "certs"
    if not d.exists():
        run([str(bin_dir / "tdswitch-certs"), str(d)], 60)
    return d


def median(values):
    v = sorted(values)
    return v[len(v) // 2] if len(v) % 2 else (v[len(v) // 2 - 1] + v[len(v) // 2]) / 2


def lockstep(bin_dir, tmp, llp, hlp, episodes, pairs, quick=False):
    """Lockstep against ddsperf, alternated pair by pair (ddsperf listener, then the launch), the
    median ratio; then ddsperf's other modes and placements, the placements of the launch (the
    per-exchange breakdown) and --secure, once each in the same run."""
    cpu = sorted(os.sched_getaffinity(0))[-1]  # where a default launch puts every node
    ratios, perf, ours = [], [], []
    for _ in range(pairs):
        perf.append(ddsperf_round_trips("listener"))
        ours.append(launch_lockstep(bin_dir, tmp, "default", llp, hlp, episodes, []))
        ratios.append(ours[-1]["exchanges_per_s"] / perf[-1] if perf[-1] else 0.0)
    best = sorted(ours, key=lambda r: r["exchanges_per_s"])[len(ours) // 2]
    r = {"episodes": episodes, "pairs": pairs, "cpu": cpu,
         "ddsperf_listener_round_trips_per_s": perf, "exchanges_per_s_runs": [o["exchanges_per_s"] for o in ours],
         "ratio_to_listener_pairs": ratios, "ratio_to_listener": median(ratios),
         "exchanges_per_s": best["exchanges_per_s"], "agent_steps_per_s": best["agent_steps_per_s"]}
    if quick:
        return r
    r["ddsperf_waitset_round_trips_per_s"] = ddsperf_round_trips("waitset")
    r["ddsperf_listener_pinned_round_trips_per_s"] = ddsperf_round_trips("listener", cpu)
    r["ddsperf_waitset_pinned_round_trips_per_s"] = ddsperf_round_trips("waitset", cpu)
    r["ratio_to_waitset"] = r["exchanges_per_s"] / r["ddsperf_waitset_round_trips_per_s"]
    # One exchange is two round trips (one per agent); ddsperf's is one.
    r["agent_round_trips_over_ddsperf_pinned_listener"] = 2 * r["exchanges_per_s"] / r["ddsperf_listener_pinned_round_trips_per_s"]
    r["breakdown"] = {"one CPU, SCHED_BATCH, plant on the receive thread (the default)": best,
                      "one CPU, SCHED_BATCH, plant on its own thread (deploy.plant_delivery=waitset)": launch_lockstep(
                          bin_dir, tmp, "waitset", llp, hlp, episodes, ["--set", "deploy.plant_delivery=waitset"]),
                      "one CPU, normal scheduling": launch_lockstep(bin_dir, tmp, "normal", llp, hlp, episodes,
                                                                    ["--sched", "normal"]),
                      "not pinned, normal scheduling (the placement before issue 16)": launch_lockstep(
                          bin_dir, tmp, "unpinned", llp, hlp, episodes, ["--cpus", "none", "--sched", "normal"])}
    sec = launch_lockstep(bin_dir, tmp, "secure", llp, hlp, episodes, ["--secure", str(certs(bin_dir, tmp))])
    r["secure_exchanges_per_s"] = sec["exchanges_per_s"]
    r["secure_over_plain"] = sec["exchanges_per_s"] / r["exchanges_per_s"]
    return r


def scaling(bin_dir, steps):
    """The synthetic lockstep (bench/lockstep_scaling.cpp) with 1, 2, 4 and 8 controllers."""
    rows = {}
    for placement, args in (("one_cpu_batch", []), ("one_cpu_batch_listener_plant", ["--plant", "listener"]),
                            ("not_pinned", ["--cpus", "none", "--sched", "normal"])):
        out = run([str(bin_dir / "lockstep_scaling"), "--steps", str(steps)] + args, 600).stdout
        rows[placement] = [{"agents": int(a), "exchanges_per_s": float(b), "us_per_exchange": float(c),
                            "us_per_agent": float(d)}
                           for a, b, c, d in re.findall(r"^(\d+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)$", out, re.M)]
    return rows


def start_cyclictest(cpu, period_us, prefix):
    """cyclictest for the whole of a run, on its CPU at its period (tests/deploy/machine_baseline.py
    reads what it writes: every wake-up with its CLOCK_MONOTONIC time)."""
    proc = subprocess.Popen(["cyclictest", "-q", "--default-system", "-a", str(cpu), "-i", str(period_us), "-D", "600",
                             "--spike=1", "--spike-nodes=200000", "--json=%s.json" % prefix],
                            stdout=open(prefix + ".txt", "w"), stderr=subprocess.DEVNULL, start_new_session=True)
    proc.started = time.monotonic()
    return proc


def stop_cyclictest(proc, prefix):
    time.sleep(max(0.0, proc.started + 3.0 - time.monotonic()))  # its SIGINT handler is set within the first seconds
    proc.send_signal(2)
    try:
        proc.wait(20)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        return None
    b = machine_baseline.load(prefix + ".txt", prefix + ".json")
    return {"wakeups": b.cycles, "median_us": b.percentile_ns(0.5) / 1e3, "p99_us": b.percentile_ns(0.99) / 1e3,
            "max_us": b.sorted[-1] / 1e3}


def realtime(bin_dir, tmp, game, llp, hlp, episodes, horizon, secure=False, tag=""):
    """A real-time launch with cyclictest running alongside on the same CPU at the same period: the
    plant's wake-up lateness and its command round trip against the machine's own wake-ups."""
    out = tmp / ("rt-" + game + ("-secure" if secure else "") + tag)
    env = {k: v for k, v in os.environ.items() if k != "CYCLONEDDS_URI"}
    extra = ["--secure", str(certs(bin_dir, tmp))] if secure else []
    cpu = sorted(os.sched_getaffinity(0))[-1]  # a realtime launch's 'auto'
    period_us = 10000 if game == "hallway" else 100000
    prefix = str(tmp / ("cyc-" + out.name))
    cyc = start_cyclictest(cpu, period_us, prefix) if shutil.which("cyclictest") else None
    try:
        time.sleep(1)
        run([str(bin_dir / "tdswitch-launch"), game + "-deploy", "--out", str(out), "--pace", "realtime", "--episodes",
             str(episodes), "--set", "%s.horizon=%s" % (game, horizon), "--llp", llp, "--hlp", hlp,
             "--run", "rt%d%s%s%s" % (os.getpid(), game[0], "s" if secure else "", tag), "--quiet"] + extra, 600, env=env)
    finally:
        base = stop_cyclictest(cyc, prefix) if cyc else None
    r = json.loads((out / "summary.json").read_text())["realtime"]
    keep = ("period_s", "ticks", "deadline_misses", "missed_periods", "lateness_median_us", "lateness_p99_us",
            "lateness_max_us", "round_trip_median_us", "round_trip_p99_us", "round_trip_max_us", "cpus")
    result = {k: r[k] for k in keep}
    result["cyclictest"] = base
    if base:
        result["lateness_p99_over_cyclictest_p99"] = r["lateness_p99_us"] / max(base["p99_us"], 1.0)
        result["round_trip_median_minus_cyclictest_median_us"] = r["round_trip_median_us"] - base["median_us"]
        result["round_trip_p99_over_cyclictest_p99"] = r["round_trip_p99_us"] / max(base["p99_us"], 1.0)
    return result


def placements(bin_dir, tmp, llp, hlp, episodes, rounds):
    """Lockstep hallway-deploy in the three placements --cpus can take, alternated round by round:
    auto (its calibration included: the launch's wall clock, not the plant's), the last CPU, none."""
    cpu = sorted(os.sched_getaffinity(0))[-1]
    env = {k: v for k, v in os.environ.items() if k != "CYCLONEDDS_URI"}
    rows = {"auto": [], "cpu%d" % cpu: [], "none": []}
    picked = []
    for i in range(rounds):
        for name, cpus in (("auto", "auto"), ("cpu%d" % cpu, str(cpu)), ("none", "none")):
            out = tmp / ("place-%s-%d" % (name, i))
            t0 = time.monotonic()
            p = run([str(bin_dir / "tdswitch-launch"), "hallway-deploy", "--out", str(out), "--episodes", str(episodes),
                     "--pace", "lockstep", "--llp", llp, "--hlp", hlp, "--cpus", cpus,
                     "--run", "pl%d%s%d" % (os.getpid(), name, i)], 600, env=env)
            wall = time.monotonic() - t0
            s = json.loads((out / "summary.json").read_text())
            rows[name].append({"launch_wall_s": wall, "exchanges_per_s": s["exchanges_per_s"],
                               "exchanges_per_launch_s": s["dds"]["steps"] / wall})
            if name == "auto":
                picked.append(s.get("launcher", {}).get("placement", ""))
    r = {"episodes": episodes, "rounds": rounds, "cpu": cpu, "runs": rows, "auto_picked": picked}
    for name, v in rows.items():
        r[name + "_median_launch_wall_s"] = median([x["launch_wall_s"] for x in v])
        r[name + "_median_exchanges_per_s"] = median([x["exchanges_per_s"] for x in v])
    fastest = min(r[n + "_median_launch_wall_s"] for n in rows if n != "auto")
    r["auto_over_faster_wall"] = r["auto_median_launch_wall_s"] / fastest
    return r


def python_package(build, bin_dir, hallway, episodes=300):
    """bench/python_bench.py's rows (the interpreter the package was built for)."""
    python = os.environ.get("TDSWITCH_PYTHON", "/usr/bin/python3")
    env = dict(os.environ, PYTHONPATH=str(Path(build) / "python"))
    out = run([python, str(ROOT / "bench" / "python_bench.py"), str(bin_dir), *hallway, str(episodes)], 1800, env=env)
    return json.loads(out.stdout.strip().splitlines()[-1])


def python_rows(p):
    return [("Python dict loop, hallway-deploy (env + LLP agents + switch, one call per agent per step)",
             fmt(p["python_dict_agent_steps_per_s"] / 1e3, " k agent-steps/s"),
             "%s of the C++ loop (%s M agent-steps/s, same run)" % (fmt(p["python_dict_over_cpp"]),
                                                                    fmt(p["cpp_loop_agent_steps_per_s"] / 1e6))),
            ("  batched form (one array of all agents' actions per step)",
             fmt(p["python_batched_agent_steps_per_s"] / 1e3, " k agent-steps/s"),
             "%s of the C++ loop (target >= 0.05)" % fmt(p["python_batched_over_cpp"])),
            ("  tdswitch.run from Python / the tdswitch executable (median of 3 alternated)",
             fmt(p["tdswitch_run_over_executable"]), "target >= 0.95"),
            ("  a user's game in Python under the C++ driver (examples/python/cart_game.py, pretrain)",
             fmt(p["user_game_agent_steps_per_s"] / 1e3, " k agent-steps/s"),
             "%s of the C++ loop over the hallway" % fmt(p["user_game_agent_steps_per_s"] / p["cpp_loop_agent_steps_per_s"]))]


def fmt(v, unit=""):
    if v is None:
        return "-"
    if isinstance(v, float):
        v = ("%.0f" % v) if abs(v) >= 100 else ("%.1f" % v if abs(v) >= 10 else "%.2f" % v)
    return "%s%s" % (v, unit)


def ratios(res):
    """The figures a user can check on any host: each against its baseline of the same run."""
    f, ls, rt = res["facl"], res["lockstep"], res["realtime"]
    lines = ["fuzzylite / our sparse FACL inference, same 2401-rule system: %sx" % fmt(f.get("fuzzylite_over_sparse")),
             "lockstep hallway-deploy exchanges/s / ddsperf listener round trips/s (same loopback config): %s" % fmt(
                 ls["ratio_to_listener"])]
    for game in ("hallway", "territory"):
        r = rt[game]
        if r.get("cyclictest"):
            lines.append("real time %s (%d Hz): plant lateness p99 / cyclictest p99 (same CPU, period, run): %sx; "
                         "round trip median - cyclictest median: %s us; round trip p99 / cyclictest p99: %sx" % (
                             game, round(1 / r["period_s"]), fmt(r["lateness_p99_over_cyclictest_p99"]),
                             fmt(r["round_trip_median_minus_cyclictest_median_us"]), fmt(r["round_trip_p99_over_cyclictest_p99"])))
        else:
            lines.append("real time %s: no cyclictest (apt-get install rt-tests)" % game)
    return "\n".join(lines)


def table(res):
    f, ip, ls = res["facl"], res.get("in_process"), res["lockstep"]
    rows = [("FACL inference, 4 x 7 MFs, 2401 rules: sparse (ours)", fmt(f["sparse_ns"], " ns"), "baseline"),
            ("  dense reference (every rule)", fmt(f["dense_ns"], " ns"), fmt(f.get("dense_over_sparse"), "x slower")),
            ("  fuzzylite 6, same system", fmt(f["fuzzylite_ns"] and f["fuzzylite_ns"] / 1e3, " us"),
             fmt(f.get("fuzzylite_over_sparse"), "x slower (target >= 1000x)")),
            ("FACL full learning step (inference, TD, both updates)", fmt(f["step_learning_ns"], " ns"), ""),
            ("  greedy step", fmt(f["step_greedy_ns"], " ns"), ""),
            ("  learning step, territory (4 x 11, 14641 rules)", fmt(f["step_learning_territory_ns"], " ns"), ""),
            ("in-process hallway-pretrain", fmt(ip["hallway"]["agent_steps_per_s"] / 1e6, " M agent-steps/s"), ""),
            ("in-process territory-pretrain", fmt(ip["territory"]["agent_steps_per_s"] / 1e6, " M agent-steps/s"),
             "target >= 3 M"),
            ("ddsperf ping/pong, loopback, listener delivery (median of %d)" % ls["pairs"],
             fmt(median(ls["ddsperf_listener_round_trips_per_s"]), " round trips/s"), "baseline"),
            ("  waitset delivery", fmt(ls["ddsperf_waitset_round_trips_per_s"], " round trips/s"), ""),
            ("  listener, both on CPU %d" % ls["cpu"], fmt(ls["ddsperf_listener_pinned_round_trips_per_s"], " round trips/s"), ""),
            ("  waitset, both on CPU %d" % ls["cpu"], fmt(ls["ddsperf_waitset_pinned_round_trips_per_s"], " round trips/s"), ""),
            ("lockstep hallway-deploy over DDS (2 agents; median of %d)" % ls["pairs"], fmt(ls["exchanges_per_s"], " exchanges/s"),
             "%s of ddsperf listener (median of pair ratios; target >= 0.7), %s of waitset" % (
                 fmt(ls["ratio_to_listener"]), fmt(ls["ratio_to_waitset"]))),
            ("  agent round trips against ddsperf listener on the same CPU", fmt(2 * ls["exchanges_per_s"], " /s"),
             fmt(ls["agent_round_trips_over_ddsperf_pinned_listener"], " of ddsperf")),
            ("  the same with --secure (DDS Security: authenticated, encrypted, access control)",
             fmt(ls.get("secure_exchanges_per_s"), " exchanges/s"), fmt(ls.get("secure_over_plain"), " of plain"))]
    if res.get("python"):
        rows += python_rows(res["python"])
    for name, b in ls["breakdown"].items():
        rows.append(("  per exchange, %s" % name, "%s us wall, %s us CPU" % (fmt(b["us_per_exchange"]), fmt(b["cpu_us_per_exchange"])),
                     "%s context switches, %s datagrams" % (fmt(b["context_switches_per_exchange"]), fmt(b["datagrams_per_exchange"]))))
    for placement, label in (("one_cpu_batch", "one CPU, SCHED_BATCH"),
                             ("one_cpu_batch_listener_plant", "one CPU, plant answering in its listener"),
                             ("not_pinned", "not pinned")):
        for row in res["scaling"][placement]:
            rows.append(("synthetic lockstep, %d controller%s, %s" % (row["agents"], "s" if row["agents"] > 1 else "", label),
                         fmt(row["us_per_exchange"], " us/exchange"), fmt(row["us_per_agent"], " us per agent")))
    for game in ("hallway", "territory"):
        r = res["realtime"][game]
        hz = round(1 / r["period_s"])
        rows.append(("real time %s, %d Hz, %d ticks: lateness median / p99 / max" % (game, hz, r["ticks"]),
                     "%s / %s / %s us" % (fmt(r["lateness_median_us"]), fmt(r["lateness_p99_us"]), fmt(r["lateness_max_us"])),
                     "%d deadline misses, %d missed periods" % (r["deadline_misses"], r["missed_periods"])))
        rows.append(("  command round trip median / p99 / max", "%s / %s / %s us" % (
            fmt(r["round_trip_median_us"]), fmt(r["round_trip_p99_us"]), fmt(r["round_trip_max_us"])), "target median < 150 us, p99 < 500 us" if game == "hallway" else "p99 target < 2 ms"))
        if game == "hallway" and res["realtime"].get("hallway_secure"):
            q = res["realtime"]["hallway_secure"]
            rows.append(("  the same with --secure: round trip median / p99 / max", "%s / %s / %s us" % (
                fmt(q["round_trip_median_us"]), fmt(q["round_trip_p99_us"]), fmt(q["round_trip_max_us"])),
                "%d deadline misses, %d missed periods" % (q["deadline_misses"], q["missed_periods"])))
        for i, extra in enumerate(res["realtime"].get("hallway_runs", [])[1:] if game == "hallway" else [], 2):
            rows.append(("  run %d: round trip median / p99 / max" % i, "%s / %s / %s us" % (
                fmt(extra["round_trip_median_us"]), fmt(extra["round_trip_p99_us"]), fmt(extra["round_trip_max_us"])),
                "%d deadline misses, %d missed periods%s" % (extra["deadline_misses"], extra["missed_periods"],
                    "; cyclictest median / p99 / max %.0f / %.0f / %.0f us" % (
                        extra["cyclictest"]["median_us"], extra["cyclictest"]["p99_us"], extra["cyclictest"]["max_us"])
                    if extra.get("cyclictest") else "")))
        c = r.get("cyclictest")
        if c:
            rows.append(("  cyclictest on the same CPU, same period, same run: median / p99 / max",
                         "%.0f / %.0f / %.0f us" % (c["median_us"], c["p99_us"], c["max_us"]),
                         "the machine's own wake-up latency; plant lateness p99 %s of it, round trip median %s us above its median" % (
                             fmt(r["lateness_p99_over_cyclictest_p99"], "x"), fmt(r["round_trip_median_minus_cyclictest_median_us"]))))
    pl = res.get("placements")
    if pl:
        for name in ("auto", "cpu%d" % pl["cpu"], "none"):
            rows.append(("lockstep placement --cpus %s (%d episodes, median of %d alternated)" % (
                name.replace("cpu", "") if name.startswith("cpu") else name, pl["episodes"], pl["rounds"]),
                "%s s launch wall, %s exchanges/s" % (fmt(pl[name + "_median_launch_wall_s"]), fmt(pl[name + "_median_exchanges_per_s"])),
                ("%s of the faster fixed placement's wall time; picked: %s" % (fmt(pl["auto_over_faster_wall"]), "; ".join(sorted(set(pl["auto_picked"])))))
                if name == "auto" else ""))
    w0 = max(len(r[0]) for r in rows)
    w1 = max(len(r[1]) for r in rows)
    lines = ["| %-*s | %-*s | %s |" % (w0, "what", w1, "measured", "against"),
             "|%s|%s|---|" % ("-" * (w0 + 2), "-" * (w1 + 2))]
    lines += ["| %-*s | %-*s | %s |" % (w0, a, w1, b, c) for a, b, c in rows]
    m = res["machine"]
    lines.append("")
    lines.append("Machine: %s, %d CPUs, Linux %s, load %.2f at start, %s." % (m["cpu"], m["cpus"], m["kernel"],
                                                                          m["load_1min_at_start"], m["date"]))
    return "\n".join(lines)


def measure_the_rest(res, bin_dir, tmp, quick, hallway):
    """Everything but real time: FACL, in-process, lockstep against ddsperf, scaling, placements.
    quick: only what the ratios need (FACL against fuzzylite, lockstep against ddsperf)."""
    print("bench: FACL inference and step ...", file=sys.stderr)
    res["facl"] = facl(bin_dir, tmp, 2 if quick else 5)
    if not quick:
        print("bench: in-process pretraining ...", file=sys.stderr)
        res["in_process"] = in_process(bin_dir, tmp, quick)
    print("bench: lockstep over DDS against ddsperf ...", file=sys.stderr)
    res["lockstep"] = lockstep(bin_dir, tmp, *hallway, 10 if quick else 30, 1 if quick else 3, quick)
    if quick:
        return
    print("bench: the Python package ...", file=sys.stderr)
    res["python"] = python_package(res["build"], bin_dir, hallway)
    print("bench: lockstep scaling with the number of controllers ...", file=sys.stderr)
    res["scaling"] = scaling(bin_dir, 20000)
    print("bench: lockstep placements (auto, the last CPU, none) ...", file=sys.stderr)
    res["placements"] = placements(bin_dir, tmp, *hallway, 300, 3)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--out", help="the results as JSON (default: bench/results.json; with --quick none)")
    ap.add_argument("--quick", action="store_true",
                    help="only the ratios to the baselines of the same run, in a few minutes (a smoke run)")
    ap.add_argument("--realtime-only", action="store_true",
                    help="measure only the real-time runs; the other sections are kept from --out")
    ap.add_argument("--python-only", action="store_true", help="measure only the Python package's rows")
    a = ap.parse_args()
    if a.python_only:
        with tempfile.TemporaryDirectory(prefix="tdswitch-bench.") as d:
            bin_dir = Path(a.build).resolve() / "bin"
            p = python_package(a.build, bin_dir, policies(bin_dir, Path(d), "hallway"))
        print(json.dumps(p))
        for row in python_rows(p):
            print(" | ".join(row))
        print("machine: %s, %d CPUs, load %.2f" % (machine()["cpu"], machine()["cpus"], machine()["load_1min_at_start"]))
        return
    if a.out is None and not a.quick:
        a.out = str(ROOT / "bench" / "results.json")
    bin_dir = Path(a.build).resolve() / "bin"
    for exe in ("tdswitch", "tdswitch-launch", "tdswitch-certs", "facl_bench", "lockstep_scaling"):
        if not (bin_dir / exe).exists():
            sys.exit("bench: %s not found in %s (build first: cmake --build %s)" % (exe, bin_dir, a.build))
    for tool, package in (("ddsperf", "cyclonedds-tools"), ("cyclictest", "rt-tests")):
        if not shutil.which(tool):
            sys.exit("bench: %s not found (apt-get install %s)" % (tool, package))
    started = time.monotonic()
    res = {"machine": machine(), "build": a.build}
    if a.realtime_only:
        kept = json.loads(Path(a.out).read_text())
        res = {k: v for k, v in kept.items() if k not in ("realtime", "table")}
        res["machine_realtime"] = machine()
    with tempfile.TemporaryDirectory(prefix="tdswitch-bench.") as d:
        tmp = Path(d)
        hallway = policies(bin_dir, tmp, "hallway")
        territory = policies(bin_dir, tmp, "territory")
        if not a.realtime_only:
            measure_the_rest(res, bin_dir, tmp, a.quick, hallway)
        print("bench: real time, cyclictest alongside ...", file=sys.stderr)
        if a.quick:
            res["realtime"] = {"hallway": realtime(bin_dir, tmp, "hallway", *hallway, 5, 2),
                               "territory": realtime(bin_dir, tmp, "territory", *territory, 1, 10)}
        else:
            # The hallway's 100 Hz loop: 3 runs of 60 s (30 episodes of 2 s).
            runs = [realtime(bin_dir, tmp, "hallway", *hallway, 30, 2, tag=str(i)) for i in range(3)]
            res["realtime"] = {"hallway": runs[0], "hallway_runs": runs,
                               "hallway_secure": realtime(bin_dir, tmp, "hallway", *hallway, 10, 2, True),
                               "territory": realtime(bin_dir, tmp, "territory", *territory, 2, 10)}
    res["ratios"] = ratios(res)
    res["wall_time_s"] = round(time.monotonic() - started, 1)
    if not a.quick:
        res["table"] = table(res)
        print(res["table"])
        print()
    print(res["ratios"])
    m = res["machine"]
    print("machine: %s, %d CPUs, load %.2f at start; bench took %.0f s" % (m["cpu"], m["cpus"], m["load_1min_at_start"],
                                                                      res["wall_time_s"]))
    if a.out:
        Path(a.out).write_text(json.dumps(res, indent=2) + "\n")
        print("written: %s" % a.out)
    needed = [res["facl"].get("fuzzylite_over_sparse"), res["lockstep"].get("ratio_to_listener")] + [
        res["realtime"][g].get("lateness_p99_over_cyclictest_p99") for g in ("hallway", "territory")]
    if any(v is None for v in needed):
        sys.exit("bench: a ratio is missing (see above)")


if __name__ == "__main__":
    main()
