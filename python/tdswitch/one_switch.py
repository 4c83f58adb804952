"""What a user meets who trains one switch and deploys it on one LLP, from a cross-evaluation folder.

A mean over many LLPs and switch seeds hides how much one switch can differ from another. Per mode
and schedule, this prints three figures (`tdswitch evaluate --pretrain-seeds ...` wrote the folder):

  spread       for each LLP, the mean success of each switch-training seed over the deployment
               seeds; the spread is the best seed's minus the worst's (a rule has one "seed": 0)
  calm         the learning fraction in the runs where `off` never fails (nothing to adapt to)
  on-below-off the success minus `off`'s, in the runs where `on` succeeds less than `off` in
               every segment (where learning only hurts)

  tdswitch-one-switch DIR [--json]
"""
import argparse
import collections
import json
import statistics
import sys

from .bootstrap import mode_of


def team_segments(summary):
    """The team's success in each segment (the worst agent's), as the segment judgement takes it."""
    return [min(a["segment_success"] for a in c["agents"].values()) for c in summary.get("changes", [])]


def load(folder):
    try:
        with open(f"{folder}/cross_evaluation.json") as f:
            report = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"tdswitch-one-switch: cannot read {folder}/cross_evaluation.json: {e}")
    runs = []
    for run in report.get("runs", []):
        path = f"{folder}/{run['out']}/summary.json"
        try:
            with open(path) as f:
                summary = json.load(f)
        except (OSError, json.JSONDecodeError) as e:
            sys.exit(f"tdswitch-one-switch: cannot read {path}: {e}")
        episodes = summary["team"]["episodes"]
        label = run["label"]
        switch_seed = int(label.rpartition("-st")[2]) if mode_of(label) != label else 0
        runs.append({"mode": mode_of(label), "switch_seed": switch_seed, "llp": run["llp"], "seed": run["seed"],
                     "schedule": run["schedule"], "success": run["success"],
                     "learning": run["learning_episodes"] / episodes, "segments": team_segments(summary)})
    return report.get("schedules", sorted({r["schedule"] for r in runs})), runs


def figures(schedules, runs):
    """{schedule: {mode: {...}}} with the three figures (None where no run qualifies)."""
    by_key = {(r["mode"], r["llp"], r["schedule"], r["seed"], r["switch_seed"]): r for r in runs}
    for needed in ("off", "on"):
        if not any(r["mode"] == needed for r in runs):
            sys.exit(f"tdswitch-one-switch: the folder has no '{needed}' runs (evaluate with --modes ...,off,on)")
    off = {(r["llp"], r["schedule"], r["seed"]): r for r in runs if r["mode"] == "off"}
    on = {(r["llp"], r["schedule"], r["seed"]): r for r in runs if r["mode"] == "on"}
    calm = {k for k, r in off.items() if r["success"] == 1.0}
    hurt = {k for k, r in off.items() if k in on and r["segments"] and
            all(a < b for a, b in zip(on[k]["segments"], r["segments"]))}
    modes = list(dict.fromkeys(r["mode"] for r in runs))
    out = {}
    for sched in schedules:
        out[sched] = {}
        for mode in modes:
            mine = [r for r in runs if r["mode"] == mode and r["schedule"] == sched]
            per_llp_seed = collections.defaultdict(lambda: collections.defaultdict(list))
            for r in mine:
                per_llp_seed[r["llp"]][r["switch_seed"]].append(r["success"])
            spreads = [max(map(statistics.mean, s.values())) - min(map(statistics.mean, s.values()))
                       for s in per_llp_seed.values()]
            calm_runs = [r["learning"] for r in mine if (r["llp"], sched, r["seed"]) in calm]
            hurt_runs = [r["success"] - off[(r["llp"], sched, r["seed"])]["success"] for r in mine
                         if (r["llp"], sched, r["seed"]) in hurt]
            switch_seeds = len({r["switch_seed"] for r in mine})
            out[sched][mode] = {
                "switch_seeds": switch_seeds,
                "spread_median": statistics.median(spreads) if spreads and switch_seeds > 1 else None,
                "spread_max": max(spreads) if spreads and switch_seeds > 1 else None,
                "spread_llps_over_0.05": sum(s > 0.05 for s in spreads) if switch_seeds > 1 else None,
                "llps": len(per_llp_seed),
                "calm_runs": len(calm_runs),
                "calm_learning_mean": statistics.mean(calm_runs) if calm_runs else None,
                "calm_learning_max": max(calm_runs) if calm_runs else None,
                "hurt_runs": len(hurt_runs),
                "hurt_llps": len({r["llp"] for r in mine if (r["llp"], sched, r["seed"]) in hurt}),
                "hurt_vs_off_mean": statistics.mean(hurt_runs) if hurt_runs else None,
                "hurt_vs_off_worst": min(hurt_runs) if hurt_runs else None,
            }
    return out


def markdown(figs):
    def f(v, fmt):
        return "-" if v is None else format(v, fmt)

    lines = ["| schedule | mode | spread over switch seeds: median, max (LLPs over 0.05) | learning where `off` never "
             "fails: mean, max (runs) | success - `off` where `on` < `off` in every segment: mean, worst (runs, LLPs) |",
             "|---|---|---|---|---|"]
    for sched, modes in figs.items():
        for mode, x in modes.items():
            spread = ("- (no switch training)" if x["spread_median"] is None else
                      f"{f(x['spread_median'], '.3f')}, {f(x['spread_max'], '.3f')} "
                      f"({x['spread_llps_over_0.05']}/{x['llps']})")
            calm = f"{f(x['calm_learning_mean'], '.2%')}, {f(x['calm_learning_max'], '.2%')} ({x['calm_runs']})"
            hurt = (f"{f(x['hurt_vs_off_mean'], '+.4f')}, {f(x['hurt_vs_off_worst'], '+.4f')} "
                    f"({x['hurt_runs']}, {x['hurt_llps']})")
            lines.append(f"| {sched} | {mode} | {spread} | {calm} | {hurt} |")
    return "\n".join(lines).replace("%", " %")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("folder")
    p.add_argument("--json", action="store_true", help="the figures as JSON instead of a Markdown table")
    a = p.parse_args(argv)
    figs = figures(*load(a.folder))
    print(json.dumps(figs, indent=2, sort_keys=True) if a.json else markdown(figs))


if __name__ == "__main__":
    main()
