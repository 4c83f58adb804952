#!/usr/bin/env python3
"""Time to name a failed node (issue 15, "Must show"; not CI): random trials that each start a
hallway-deploy launch, send one signal to one node at a random moment, and time what follows.

  python3 bench/failure_bench.py [--build build] [--trials 50] [--seed N] [--out bench/failure_results.json]
                                 [--kinds rt-kill-plant,rt-kill-controller,...]

Kinds (KIND = PACE-SIGNAL-NODE):
  rt-kill-{plant,controller,switch}   --pace realtime, SIGKILL (kill -9)
  rt-term-{plant,controller,switch}   --pace realtime, SIGTERM
  ls-kill-{plant,controller,switch}   --pace lockstep, SIGKILL
"controller" is one of the two controllers, drawn per trial; "switch" is switch/team.
The trials cycle through the kinds in an order shuffled per cycle, the real-time SIGKILL kinds twice
per cycle (the issue's 2.5 s target is about them). The seed (printed) draws the order, each trial's
--seed, the node and the moment: in real time, a wait drawn uniformly from [1, 8] s after the plant
has created episodes.csv (an episode of this LLP lasts about 15 s at 100 Hz, so the signal comes in
the first or second episode, mid-episode: the plant's line gives the episode and step); in lockstep,
[0, 1.5] s after the first two episodes are written (tens of episodes a second).

"Named", as the deploy.failure_* tests measure it: the time from the signal to the first line,
written after the signal, that names the node: in the plant's log for a controller or the switch, in
the launcher's output for the plant. Also timed: the node gone (exited, a zombie counts), every
node gone, the launcher's exit and its line naming the node; checked: summary.failed.json written,
the launcher's exit status, no node left running. Files are polled every 5 ms.
The policies are the deploy tests' small ones (tests/deploy/common.sh). Every wait has a timeout;
each launch runs in its own session and is ended by its process group, its nodes also by PID.
"""
import argparse
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NODES = ("plant", "controller", "switch")
KINDS = ["%s-%s-%s" % (p, s, n) for p, s in (("rt", "kill"), ("rt", "term"), ("ls", "kill")) for n in NODES]
CYCLE = KINDS + ["rt-kill-%s" % n for n in NODES]  # the real-time SIGKILL kinds twice per cycle
POLL_S = 0.005


def now():
    return time.monotonic()


def run(cmd, timeout, env):
    r = subprocess.run(cmd, timeout=timeout, capture_output=True, text=True, env=env)
    if r.returncode != 0:
        sys.exit("failure_bench: %s failed (exit %d): %s" % (cmd[0], r.returncode, (r.stderr or "").strip()[-800:]))


def rows(path):
    try:
        with open(path, "rb") as f:
            return f.read().count(b"\n")
    except FileNotFoundError:
        return 0


def gone(pid):
    """Exited (a zombie counts: the launcher reaps every 10 ms)."""
    try:
        return Path("/proc/%d/stat" % pid).read_text().rsplit(")", 1)[1].split()[0] == "Z"
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return True


def ours(pid):
    try:
        return b"tdswitch" in Path("/proc/%d/cmdline" % pid).read_bytes()
    except (FileNotFoundError, ProcessLookupError):
        return False


def new_line_naming(path, offset, role):
    """The first line of `path` past byte `offset` that contains `role`, or None."""
    try:
        with open(path, "rb") as f:
            f.seek(offset)
            text = f.read().decode("utf-8", "replace")
    except FileNotFoundError:
        return None
    for line in text.splitlines():
        if role in line:
            return line.strip()
    return None


def size(path):
    try:
        return os.path.getsize(path)
    except FileNotFoundError:
        return 0


def pct(values, q):
    """Nearest-rank percentile."""
    v = sorted(values)
    if not v:
        return None
    k = max(1, int(-(-q * len(v) // 100)))  # ceil(q/100 * n)
    return v[min(k, len(v)) - 1]


def trial(i, kind, rng, bin_dir, tmp, llp, hlp, env):
    pace, sig_name, node = kind.split("-")
    realtime = pace == "rt"
    out = tmp / ("trial%02d" % i)
    out_log = tmp / ("trial%02d.out" % i)
    seed = rng.randint(1, 1000)
    episodes = 50 if realtime else 3000
    cmd = [str(bin_dir / "tdswitch-launch"), "hallway-deploy", "--out", str(out), "--run", "fb%d-%d" % (os.getpid(), i),
           "--pace", "realtime" if realtime else "lockstep", "--episodes", str(episodes), "--seed", str(seed),
           "--llp", llp, "--hlp", hlp, "--quiet"]
    delay = rng.uniform(1.0, 8.0) if realtime else rng.uniform(0, 1.5)
    agent_pick = rng.random()
    r = {"trial": i, "kind": kind, "seed": seed, "delay_s": round(delay, 3)}
    f = open(out_log, "wb")
    launch = subprocess.Popen(cmd, env=env, stdout=f, stderr=subprocess.STDOUT, start_new_session=True)
    pids = {}
    try:
        t_start = now()
        need = 1 if realtime else 1 + 2 * 2  # real time: the header; lockstep: two episodes of two agents
        while rows(out / "episodes.csv") < need and launch.poll() is None and now() - t_start < 60:
            time.sleep(0.02)
        if rows(out / "episodes.csv") < need:
            r["error"] = "episodes.csv not started within 60 s (launcher %s)" % launch.poll()
            return r
        r["startup_s"] = round(now() - t_start, 2)
        time.sleep(delay)
        for line in (out / "logs" / "pids.txt").read_text().splitlines():
            role, pid = line.split()
            pids[role] = int(pid)
        controllers = sorted(k for k in pids if k.startswith("controller/"))
        role = {"plant": "plant", "switch": "switch/team",
                "controller": controllers[int(agent_pick * len(controllers))]}[node]
        victim = pids[role]
        r["role"] = role
        r["episodes_done"] = (rows(out / "episodes.csv") - 1) // max(1, len(controllers))
        if launch.poll() is not None or gone(victim):
            r["error"] = "%s not running at the moment drawn (launcher %s)" % (role, launch.poll())
            return r
        plant_log, plant_off = out / "logs" / "plant.log", size(out / "logs" / "plant.log")
        launch_off = size(out_log)
        sig = signal.SIGKILL if sig_name == "kill" else signal.SIGTERM
        t0 = now()
        os.kill(victim, sig)
        nodes = {k: v for k, v in pids.items() if k != "launcher"}
        t = {}
        plant_line = launcher_line = None
        while now() - t0 < 25:
            el = now() - t0
            if "victim_gone" not in t and gone(victim):
                t["victim_gone"] = el
            if "all_gone" not in t and all(gone(p) for p in nodes.values()):
                t["all_gone"] = el
            if role != "plant" and plant_line is None:
                plant_line = new_line_naming(plant_log, plant_off, role)
                if plant_line is not None:
                    t["plant_named"] = el
            if launcher_line is None:
                launcher_line = new_line_naming(out_log, launch_off, role)
                if launcher_line is not None:
                    t["launcher_named"] = el
            if "launcher_exit" not in t and launch.poll() is not None:
                t["launcher_exit"] = now() - t0
                launcher_line = launcher_line or new_line_naming(out_log, launch_off, role)
                if launcher_line is not None and "launcher_named" not in t:
                    t["launcher_named"] = t["launcher_exit"]
                if role != "plant" and plant_line is None:
                    plant_line = new_line_naming(plant_log, plant_off, role)
                    if plant_line is not None:
                        t["plant_named"] = t["launcher_exit"]
                break
            time.sleep(POLL_S)
        ms = {k + "_ms": round(v * 1000, 1) for k, v in t.items()}
        r.update(ms)
        named = t.get("launcher_named") if role == "plant" else t.get("plant_named", t.get("launcher_named"))
        r["named_ms"] = round(named * 1000, 1) if named is not None else None
        r["named_by"] = "launcher" if role == "plant" else ("plant" if "plant_named" in t else
                                                              ("launcher" if "launcher_named" in t else None))
        r["plant_line"] = plant_line
        r["launcher_line"] = launcher_line
        r["launcher_exit"] = launch.poll()
        r["summary_failed_json"] = (out / "summary.failed.json").exists()
        r["left_running"] = sorted(k for k, p in pids.items() if not gone(p))
        return r
    finally:
        if launch.poll() is None:
            try:
                os.killpg(launch.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        for p in pids.values():
            if not gone(p) and ours(p):
                try:
                    os.kill(p, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        try:
            launch.wait(timeout=10)
        except subprocess.TimeoutExpired:
            r.setdefault("error", "launcher did not end within 10 s of SIGKILL")
        f.close()
        deadline = now() + 5
        while any(not gone(p) for p in pids.values()) and now() < deadline:
            time.sleep(0.02)
        subprocess.run(["rm", "-rf", str(out)], timeout=60)


def stats(values):
    return {"n": len(values), "min": min(values), "median": pct(values, 50), "p90": pct(values, 90),
            "max": max(values)} if values else {"n": 0}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--trials", type=int, default=50)
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--out", default=str(ROOT / "bench" / "failure_results.json"))
    ap.add_argument("--kinds", default=None, help="comma-separated subset of: " + ",".join(KINDS))
    a = ap.parse_args()
    seed = a.seed if a.seed is not None else int(time.time() * 1000) % 100000
    print("FAILURE_BENCH_SEED=%d (replay: --seed %d --trials %d)" % (seed, seed, a.trials), flush=True)
    rng = random.Random(seed)
    cycle = CYCLE if a.kinds is None else a.kinds.split(",")
    for k in cycle:
        if k not in KINDS:
            sys.exit("failure_bench: unknown kind %s (kinds: %s)" % (k, ",".join(KINDS)))
    order = []
    while len(order) < a.trials:
        c = list(cycle)
        rng.shuffle(c)
        order += c
    order = order[:a.trials]

    bin_dir = Path(a.build).resolve() / "bin"
    env = {k: v for k, v in os.environ.items() if k != "CYCLONEDDS_URI"}
    tmp = Path(tempfile.mkdtemp(prefix="tdswitch-failbench."))
    results = []
    started = time.time()
    load0 = os.getloadavg()[0]
    try:
        run([str(bin_dir / "tdswitch"), "run", "hallway-pretrain", "--out", str(tmp / "pre"), "--episodes", "300",
             "--quiet"], 300, env)
        llp = str(tmp / "pre" / "policies" / "llp.tdp")
        run([str(bin_dir / "tdswitch"), "run", "hallway-switch-train", "--out", str(tmp / "st"), "--episodes", "100",
             "--llp", llp, "--set", "switch_train.validate_every=0", "--quiet"], 300, env)
        hlp = str(tmp / "st" / "policies" / "hlp.tdp")
        for i, kind in enumerate(order):
            r = trial(i, kind, rng, bin_dir, tmp, llp, hlp, env)
            r["load_1min"] = round(os.getloadavg()[0], 2)
            results.append(r)
            if "error" in r:
                print("%3d %-20s ERROR %s" % (i, kind, r["error"]), flush=True)
            else:
                print("%3d %-20s %-18s after %.2f s: named %s ms by %s, gone %s ms, all gone %s ms, launcher exit %s"
                      " (%s ms), summary.failed.json %s%s" % (
                          i, kind, r["role"], r["delay_s"], r["named_ms"], r["named_by"], r.get("victim_gone_ms"),
                          r.get("all_gone_ms"), r["launcher_exit"], r.get("launcher_exit_ms"),
                          "yes" if r["summary_failed_json"] else "no",
                          ", LEFT RUNNING: %s" % r["left_running"] if r["left_running"] else ""), flush=True)
            time.sleep(0.5)
    finally:
        subprocess.run(["rm", "-rf", str(tmp)], timeout=60)

    per_kind = {}
    for kind in KINDS:
        rs = [r for r in results if r["kind"] == kind]
        if not rs:
            continue
        ok = [r for r in rs if "error" not in r]
        named = [r["named_ms"] for r in ok if r["named_ms"] is not None]
        per_kind[kind] = {
            "trials": len(rs), "errors": len(rs) - len(ok),
            "named_ms": stats(named),
            "named_within_2500ms": sum(1 for v in named if v <= 2500),
            "never_named": sum(1 for r in ok if r["named_ms"] is None),
            "victim_gone_ms": stats([r["victim_gone_ms"] for r in ok if "victim_gone_ms" in r]),
            "victim_gone_within_100ms": sum(1 for r in ok if r.get("victim_gone_ms", 1e9) <= 100),
            "all_gone_ms": stats([r["all_gone_ms"] for r in ok if "all_gone_ms" in r]),
            "launcher_exit_ms": stats([r["launcher_exit_ms"] for r in ok if "launcher_exit_ms" in r]),
            "launcher_exit_codes": sorted(set(r["launcher_exit"] for r in ok if r["launcher_exit"] is not None)),
            "summary_failed_json": sum(1 for r in ok if r["summary_failed_json"]),
            "left_running": sum(1 for r in ok if r["left_running"]),
        }
    doc = {"seed": seed, "trials": a.trials, "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(started)),
           "wall_time_s": round(time.time() - started, 1), "load_1min_at_start": round(load0, 2),
           "cpus": os.cpu_count(), "command": "python3 bench/failure_bench.py --trials %d --seed %d" % (a.trials, seed),
           "per_kind": per_kind, "results": results}
    Path(a.out).write_text(json.dumps(doc, indent=1) + "\n")

    print("\nFAILURE_BENCH_SEED=%d, %d trials in %.0f s" % (seed, len(results), doc["wall_time_s"]))
    print("%-20s %3s %4s | %-34s %7s | %-15s %7s | %-15s | %6s %5s" % (
        "kind", "n", "errs", "named ms: min / median / p90 / max", "<=2.5s", "gone ms: med/max", "<=100ms",
        "all gone med/max", "failed", "left"))
    f = lambda v: "-" if v is None else "%.0f" % v
    for kind, s in per_kind.items():
        n, g, al = s["named_ms"], s["victim_gone_ms"], s["all_gone_ms"]
        print("%-20s %3d %4d | %-34s %3d/%-3d | %-15s %3d/%-3d | %-15s | %3d/%-2d %5d" % (
            kind, s["trials"], s["errors"],
            "%s / %s / %s / %s" % (f(n.get("min")), f(n.get("median")), f(n.get("p90")), f(n.get("max"))),
            s["named_within_2500ms"], n["n"] + s["never_named"],
            "%s / %s" % (f(g.get("median")), f(g.get("max"))), s["victim_gone_within_100ms"], g["n"],
            "%s / %s" % (f(al.get("median")), f(al.get("max"))),
            s["summary_failed_json"], s["trials"] - s["errors"], s["left_running"]))
    print("(failed: runs that left summary.failed.json; left: trials with a node still running after the launcher exited)")
    print("results in %s" % a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
