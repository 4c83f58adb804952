"""How large is a difference between two modes of `tdswitch evaluate` (several LLPs)?

A paired bootstrap over the (LLP, deployment seed) blocks of one or two cross-evaluation folders:
the mean success of mode A minus that of mode B, per schedule and over all of them, and the
difference in collapsed segments, each with a 95 % interval. A learned mode's runs of several
switch seeds are averaged within their block. Blocks are resampled whole, so the schedules and the
modes of one LLP and seed stay paired.

  tdswitch-bootstrap DIR learned success-threshold        two modes of one evaluation
  tdswitch-bootstrap DIR_A learned --against DIR_B         one mode of two evaluations
"""
import argparse
import collections
import json
import random
import sys



def mode_of(label):
    """'learned-st2' -> 'learned'; 'learned-td-st1' -> 'learned-td'; other labels are their mode."""
    head, sep, tail = label.rpartition("-st")
    return head if sep and tail.isdigit() else label


def load(folder, mode):
    try:
        with open(f"{folder}/cross_evaluation.json") as f:
            report = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"tdswitch-bootstrap: cannot read {folder}/cross_evaluation.json: {e}")
    success = collections.defaultdict(list)
    collapses = collections.defaultdict(int)
    for run in report.get("runs", []):
        if mode_of(run["label"]) != mode:
            continue
        success[(run["llp"], run["seed"], run["schedule"])].append(run["success"])
        collapses[(run["llp"], run["seed"])] += run["segments"]["collapses"]
    if not success:
        labels = sorted({mode_of(r["label"]) for r in report.get("runs", [])})
        sys.exit(f"tdswitch-bootstrap: no runs of mode '{mode}' in {folder} (it has: {', '.join(labels)})")
    return report["schedules"], success, collapses


def interval(values):
    values = sorted(values)
    return values[int(0.025 * len(values))], values[int(0.975 * len(values)) - 1]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("folder")
    p.add_argument("mode", help="mode A, e.g. learned")
    p.add_argument("other", nargs="?", help="mode B in the same folder")
    p.add_argument("--against", help="the same mode in this other folder instead")
    p.add_argument("--resamples", type=int, default=4000)
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args(argv)
    if (a.other is None) == (a.against is None):
        p.error("give either a second mode or --against FOLDER")
    schedules, sa, ca = load(a.folder, a.mode)
    _, sb, cb = load(a.against or a.folder, a.other or a.mode)
    blocks = sorted({k[:2] for k in sa} & {k[:2] for k in sb})
    missing = {k[:2] for k in sa} ^ {k[:2] for k in sb}
    if missing:
        sys.exit(f"tdswitch-bootstrap: (LLP, seed) blocks in one side only: {sorted(missing)}")

    def mean(v):
        return sum(v) / len(v)

    def success_diff(chosen, scheds):
        return mean([mean(sa[(l, s, x)]) - mean(sb[(l, s, x)]) for l, s in chosen for x in scheds])

    rng = random.Random(a.seed)
    samples = [[rng.choice(blocks) for _ in blocks] for _ in range(a.resamples)]
    b_name = f"{a.other}" if a.other else f"{a.mode} in {a.against}"
    print(f"{a.mode} in {a.folder} minus {b_name}: {len(blocks)} (LLP, seed) blocks, {a.resamples} resamples")
    for scheds in [[x] for x in schedules] + ([schedules] if len(schedules) > 1 else []):
        lo, hi = interval(success_diff(c, scheds) for c in samples)
        print(f"  success {'/'.join(scheds):30s} {success_diff(blocks, scheds):+.4f}  95 % [{lo:+.4f}, {hi:+.4f}]")
    # Collapses per switch seed of a learned mode: a block's count over its runs, divided by its runs.
    runs_a = {b: len(sa[(b[0], b[1], schedules[0])]) for b in blocks}
    runs_b = {b: len(sb[(b[0], b[1], schedules[0])]) for b in blocks}

    def collapse_diff(chosen):
        return sum(ca[b] / runs_a[b] - cb[b] / runs_b[b] for b in chosen)

    lo, hi = interval(collapse_diff(c) for c in samples)
    print(f"  collapsed segments (a learned mode: per switch seed) {collapse_diff(blocks):+.2f}  95 % [{lo:+.2f}, {hi:+.2f}]")


if __name__ == "__main__":
    main()
