#!/usr/bin/env python3
"""Soak (issue 15, "Soak"; not CI): one real-time hallway-deploy launch at 100 Hz for --minutes of wall
time (default 60), with each node's RSS sampled from /proc/PID/status.

  python3 bench/soak.py [--build build] [--minutes 60] [--out bench/soak_results.json] [--seed 3]

- The policies are the deploy tests' small ones (hallway-pretrain 300 episodes, hallway-switch-train
  100 episodes, tests/deploy/common.sh).
- The episode count is chosen so that the run lasts --minutes: the same experiment is played
  in-process first (same seed, LLP and HLP; its episodes.csv is what the real-time run plays while it
  misses no deadline), and episodes are added until their steps x 0.01 s, plus an allowance per
  episode for the exchange of reports and decisions, exceed the time asked for. The launch then ends
  on its own and the plant writes summary.json.
- RSS (VmRSS, and its anonymous part RssAnon) of the launcher, the plant, both controllers and the switch every --sample seconds;
  reported: the first sample at or after 60 s, the last sample before --minutes (or before the run
  ended), and the growth between them (limit 1 MiB per node).
- From the plant's summary.json: ticks, deadline misses, missed periods, lateness and round trip.
  The plant's LoopRecorder gives min, max and mean over the whole run, median and p99 over its last
  16384 ticks (164 s at 100 Hz): the JSON says so.
Every wait has a timeout; every process started is ended by its process group.
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ROLES_RSS_LIMIT_KIB = 1024
EPISODE_ALLOWANCE_S = 0.05  # reports, decisions and the next EpisodeStart between two episodes (measured below)


def run(cmd, timeout, **kw):
    r = subprocess.run(cmd, timeout=timeout, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit("soak: %s failed (exit %d): %s" % (cmd[0], r.returncode, (r.stderr or "").strip()[-800:]))
    return r


def vmrss_kib(pid):
    """VmRSS and its anonymous part (RssAnon: heap and stacks; RssFile is mapped files that the
    kernel may drop and read back), KiB."""
    try:
        f = {}
        for line in Path("/proc/%d/status" % pid).read_text().splitlines():
            if line.startswith(("VmRSS:", "RssAnon:")):
                f[line.split(":")[0]] = int(line.split()[1])
        return (f["VmRSS"], f["RssAnon"])
    except (FileNotFoundError, ProcessLookupError, PermissionError, KeyError):
        return None


def episode_steps(csv_path):
    steps = {}
    with open(csv_path) as f:
        header = f.readline().strip().split(",")
        ie, ist = header.index("episode"), header.index("steps")
        for line in f:
            cols = line.rstrip("\n").split(",")
            steps[int(cols[ie])] = max(steps.get(int(cols[ie]), 0), int(cols[ist]))
    return [steps[k] for k in sorted(steps)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--minutes", type=float, default=60.0)
    ap.add_argument("--out", default=str(ROOT / "bench" / "soak_results.json"))
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--sample", type=float, default=10.0, help="seconds between RSS samples")
    ap.add_argument("--keep", action="store_true", help="keep the run folder (kept anyway when the launch fails)")
    ap.add_argument("--domain", type=int, default=0,
                    help="DDS domain: another than the one other launches on the machine use keeps their "
                         "participants out of this run's discovery")
    ap.add_argument("--dds-config", default="", help="a Cyclone XML file for the launch (default: the embedded one)")
    a = ap.parse_args()
    bin_dir = Path(a.build).resolve() / "bin"
    tmp = Path(tempfile.mkdtemp(prefix="tdswitch-soak."))
    env = {k: v for k, v in os.environ.items() if k != "CYCLONEDDS_URI"}
    seconds = a.minutes * 60.0

    pre, st = tmp / "pre", tmp / "st"
    run([str(bin_dir / "tdswitch"), "run", "hallway-pretrain", "--out", str(pre), "--episodes", "300", "--quiet"], 300, env=env)
    llp = str(pre / "policies" / "llp.tdp")
    run([str(bin_dir / "tdswitch"), "run", "hallway-switch-train", "--out", str(st), "--episodes", "100", "--llp", llp,
         "--set", "switch_train.validate_every=0", "--quiet"], 300, env=env)
    hlp = str(st / "policies" / "hlp.tdp")

    # The episode count: the in-process twin's steps, cumulated until they fill the time asked for.
    probe_episodes = max(200, int(seconds / 0.5))
    common = ["--seed", str(a.seed), "--llp", llp, "--hlp", hlp, "--quiet"]
    run([str(bin_dir / "tdswitch"), "run", "hallway-deploy", "--out", str(tmp / "inproc"), "--episodes",
         str(probe_episodes)] + common, 600, env=env)
    steps = episode_steps(tmp / "inproc" / "episodes.csv")
    total, episodes = 0.0, 0
    for s in steps:
        if total >= seconds + 20:
            break
        total += s * 0.01 + EPISODE_ALLOWANCE_S
        episodes += 1
    if total < seconds + 20:
        sys.exit("soak: %d in-process episodes last only %.0f s" % (len(steps), total))
    print("soak: %d episodes, expected %.1f min of real time (in-process twin: mean %.0f steps per episode)"
          % (episodes, total / 60, sum(steps[:episodes]) / episodes), flush=True)

    out_dir = tmp / "rt"
    cmd = [str(bin_dir / "tdswitch-launch"), "hallway-deploy", "--out", str(out_dir), "--pace", "realtime",
           "--run", "soak%d" % os.getpid(), "--domain", str(a.domain), "--episodes", str(episodes)] + common
    if a.dds_config:
        cmd += ["--dds-config", str(Path(a.dds_config).resolve())]
    log = open(tmp / "launch.out", "w")
    started = time.time()
    launch = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    pids = {}
    samples = []  # (t, {role: kib})
    load = []
    minute1 = final = None
    deadline_total = seconds + 15 * 60  # the run is stopped (SIGINT) if it has not ended by then
    interrupted = False
    try:
        while launch.poll() is None:
            t = time.time() - started
            if not pids and (out_dir / "logs" / "pids.txt").exists():
                for line in (out_dir / "logs" / "pids.txt").read_text().split("\n"):
                    if line.strip():
                        role, pid = line.split()
                        pids[role] = int(pid)
            if pids:
                rss = {role: vmrss_kib(pid) for role, pid in pids.items()}
                if all(v is not None for v in rss.values()):
                    samples.append((round(t, 1), rss))
                    if minute1 is None and t >= 60:
                        minute1 = samples[-1]
                    if t <= seconds:
                        final = samples[-1]
                load.append((round(t, 1), os.getloadavg()[0]))
            if t > deadline_total and not interrupted:
                print("soak: the run did not end in time; SIGINT to the launcher", flush=True)
                os.killpg(launch.pid, signal.SIGINT)
                interrupted = True
            if t > deadline_total + 60:
                break
            time.sleep(a.sample if pids else 0.2)
        rc = launch.wait(timeout=60)
    finally:
        if launch.poll() is None:
            os.killpg(launch.pid, signal.SIGKILL)
            launch.wait(timeout=10)
        for pid in pids.values():  # the nodes end with the launcher (parent-death signal); make sure
            try:
                if Path("/proc/%d/cmdline" % pid).read_bytes().find(b"tdswitch") >= 0:
                    os.kill(pid, signal.SIGKILL)
            except (FileNotFoundError, ProcessLookupError):
                pass
        log.close()
    wall = time.time() - started

    summary_path = out_dir / ("summary.json" if (out_dir / "summary.json").exists() else "summary.failed.json")
    summary = json.loads(summary_path.read_text()) if summary_path.exists() else {}
    rt = summary.get("realtime", {})
    rss = {}
    if minute1 and final:
        for role in pids:
            (a1, n1), (a2, n2) = minute1[1][role], final[1][role]
            rss[role] = {"minute1_kib": a1, "end_kib": a2, "growth_kib": a2 - a1,
                         "anon_minute1_kib": n1, "anon_end_kib": n2, "anon_growth_kib": n2 - n1,
                         "max_kib": max(s[1][role][0] for s in samples if s[0] >= minute1[0]),
                         "ok": a2 - a1 < ROLES_RSS_LIMIT_KIB}
    result = {
        "command": " ".join(["tdswitch-launch"] + cmd[1:]).replace(str(tmp), "$TMP"),
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(started)),
        "minutes_asked": a.minutes, "episodes": episodes, "wall_time_s": round(wall, 1),
        "launcher_exit": rc, "stopped_by_soak": interrupted, "summary_file": summary_path.name,
        "realtime": {k: rt.get(k) for k in ("period_s", "ticks", "deadline_misses", "missed_periods",
                                             "lateness_median_us", "lateness_p99_us", "lateness_max_us",
                                             "round_trip_median_us", "round_trip_p99_us", "round_trip_max_us",
                                             "lateness_us", "round_trip_us", "exec_us", "cpus")},
        "percentiles_note": "min, max and mean over every tick of the run; median and p99 over the plant's last "
                            "%s ticks (LoopRecorder window)" % rt.get("percentiles_over_last_ticks"),
        "domain": a.domain,
        "launcher_output": (tmp / "launch.out").read_text()[-2000:] if (tmp / "launch.out").exists() else None,
        "node_log_tails": {p.name: p.read_text()[-1500:] for p in sorted((out_dir / "logs").glob("*.log"))}
        if rc != 0 and (out_dir / "logs").exists() else None,
        "dds": summary.get("dds"), "team_success": summary.get("team", {}).get("success") if isinstance(
            summary.get("team"), dict) else None, "error": summary.get("error"),
        "rss": {"sampled_every_s": a.sample, "minute1_at_s": minute1 and minute1[0], "end_at_s": final and final[0],
                "limit_growth_kib": ROLES_RSS_LIMIT_KIB, "per_node": rss,
                "series_columns": "t, then per node [VmRSS, RssAnon] KiB",
                "series": [{"t": t, **r} for t, r in samples]},
        "load_1min": {"min": min((l for _, l in load), default=None), "max": max((l for _, l in load), default=None),
                      "mean": round(sum(l for _, l in load) / len(load), 2) if load else None,
                      "series": load[:: max(1, len(load) // 120)]},
    }
    Path(a.out).write_text(json.dumps(result, indent=1) + "\n")

    print("soak: %.1f min of wall time, %s ticks, launcher exit %s (%s)" % (wall / 60, rt.get("ticks"), rc, summary_path.name))
    print("  deadline misses %s, missed periods %s" % (rt.get("deadline_misses"), rt.get("missed_periods")))
    if rt:
        print("  lateness median %.0f us, p99 %.0f us (last %s ticks), max %.0f us, mean %.0f us (whole run)" % (
            rt["lateness_median_us"], rt["lateness_p99_us"], rt.get("percentiles_over_last_ticks"),
            rt["lateness_max_us"], rt["lateness_us"]["mean"]))
        print("  round trip median %.0f us, p99 %.0f us, max %.0f us" % (
            rt["round_trip_median_us"], rt["round_trip_p99_us"], rt["round_trip_max_us"]))
    print("  %-18s %12s %12s %10s %10s   %s" % ("VmRSS (KiB)", "t=%ss" % (minute1 and minute1[0]),
                                            "t=%ss" % (final and final[0]), "growth", "max", "RssAnon: start, end, growth"))
    for role, r in rss.items():
        print("  %-18s %12d %12d %+10d %10d   %d, %d, %+d %s" % (
            role, r["minute1_kib"], r["end_kib"], r["growth_kib"], r["max_kib"], r["anon_minute1_kib"],
            r["anon_end_kib"], r["anon_growth_kib"], "ok" if r["ok"] else "OVER 1 MiB"))
    print("  load average (1 min) during the run: min %s, mean %s, max %s" % (
        result["load_1min"]["min"], result["load_1min"]["mean"], result["load_1min"]["max"]))
    print("results in %s" % a.out)
    if not a.keep and rc == 0:
        subprocess.run(["rm", "-rf", str(tmp)], timeout=60)
    else:
        print("run folder kept: %s" % tmp)
    ok = rc == 0 and rss and all(r["ok"] for r in rss.values()) and rt.get("deadline_misses") == 0
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
