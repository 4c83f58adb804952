"""tdswitch-plot-segments: several hallway runs of the same LLP and seed, episode by episode, in one
figure: (a) TD std, (b) success (a 20-episode mean, and the success ratio of the last 100), (c) the
switch state. Made to show a collapsed segment next to the run that does not collapse.

  tdswitch-plot-segments RUN[=LABEL] RUN[=LABEL] ... --out FILE.png [--agent NAME] [--from E --to E]
"""
import argparse
import os
import sys

from . import common as tp  # noqa: E402

TOOL = "tdswitch-plot-segments"
COLOURS = ("tab:red", "tab:blue", "tab:green", "tab:orange")


def main(argv=None):
    ap = argparse.ArgumentParser(prog=TOOL, description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", help="run folders, each RUN or RUN=LABEL")
    ap.add_argument("--out", required=True, help="the PNG to write")
    ap.add_argument("--agent", default="diana")
    ap.add_argument("--from", dest="first", type=int, default=1, help="first episode drawn")
    ap.add_argument("--to", dest="last", type=int, default=0, help="last episode drawn (0: the end)")
    ap.add_argument("--title", default="")
    a = ap.parse_args(argv)
    if len(a.runs) > len(COLOURS):
        tp.fail(TOOL, f"at most {len(COLOURS)} runs")
    runs, changes = [], []
    for spec in a.runs:
        path, _, label = spec.partition("=")
        cols, changes = tp.load(TOOL, path, a.agent)
        runs.append((label or os.path.basename(os.path.normpath(path)), cols))
    fig, axes = tp.plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    for (label, cols), colour in zip(runs, COLOURS):
        ep = cols["episode"]
        keep = [i for i, e in enumerate(ep) if e >= a.first and (a.last == 0 or e <= a.last)]
        if not keep:
            tp.fail(TOOL, f"no episodes of {label} in the range asked for")
        x = [ep[i] for i in keep]
        pick = lambda values: [values[i] for i in keep]  # noqa: E731
        axes[0].plot(x, pick(cols["td_std"]), lw=0.6, color=colour, label=label)
        axes[1].plot(x, pick(cols["success_ratio"]), lw=1.0, color=colour, label=f"{label}: success ratio (last 100)")
        axes[2].step(x, [v + 0.04 * COLOURS.index(colour) for v in pick(cols["learning_on"])], lw=0.7,
                     color=colour, where="mid", label=label)
    axes[0].set_yscale("log")
    axes[0].set_title(f"(a) TD standard deviation, {a.agent}", loc="left", fontsize=10)
    axes[1].set_ylim(-0.05, 1.05)
    axes[1].set_title("(b) success ratio over the last 100 episodes", loc="left", fontsize=10)
    axes[2].set_ylim(-0.1, 1.3)
    axes[2].set_yticks([0, 1], ["off", "on"])
    axes[2].set_title("(c) learning switch", loc="left", fontsize=10)
    axes[2].set_xlabel("episode")
    for ax in axes:
        ax.legend(fontsize=8, loc="upper right")
        for c in changes:
            if c >= a.first and (a.last == 0 or c <= a.last):
                ax.axvline(c, color="gray", ls="--", lw=0.6)
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(a.out)


if __name__ == "__main__":
    main()
