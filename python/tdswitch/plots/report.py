"""The figures of `tdswitch reproduce`: reads DIR/report.json and the runs it names, writes
DIR/figures/pretrain.png, fig4.png, fig5.png, fig6.png and fig7.png, shaped like the paper's:
  pretrain  the hallway LLPs' greedy success at every pretraining checkpoint, one line per seed
  fig4      switch training (first LLP, first switch seed): TD std, TD mean, success ratio and the
            switch state of one agent, over the whole run
  fig5      the same, episodes 4,500-10,000 (the paper's zoom; a shorter run: its second half)
  fig6      the learned switch deployed on the fig6 schedule
  fig7      territory switch training: the defender's TD std and TD mean (moving average) with the
            learned switch, learning off and always on, and the learned switch's state

usage: tdswitch-plot-report DIR        Errors: one line on stderr starting with "plot_report: ", exit 2.
"""
import json
import os
import sys

from . import common as tdswitch_plots  # first: it selects matplotlib's Agg backend
from .common import draw_fig7
import matplotlib.pyplot as plt  # noqa: E402

TOOL = "plot_report"


def fail(message):
    tdswitch_plots.fail(TOOL, message)


def load(run, agent):
    return tdswitch_plots.load(TOOL, run, agent)


def window(cols, lo, hi):
    keep = [i for i, e in enumerate(cols["episode"]) if lo <= e <= hi]
    return {k: [v[i] for i in keep] for k, v in cols.items()}


def three_panels(cols, changes, title, out, lo=None, hi=None):
    if lo is not None:
        cols = window(cols, lo, hi)
        changes = [c for c in changes if lo <= c <= hi]
    ep = cols["episode"]
    fig, ax = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
    ax[0].plot(ep, cols["td_std"], lw=0.6)
    ax[0].set_ylabel("TD std")
    ax[1].plot(ep, cols["td_mean"], lw=0.6)
    ax[1].axhline(0, color="k", lw=0.3)
    ax[1].set_ylabel("TD mean")
    ax[2].plot(ep, cols["success_ratio"], color="tab:blue", lw=0.8, label="success ratio (last 100)")
    ax[2].scatter(ep, cols["learning_on"], s=1, color="tab:red", label="switch state")
    ax[2].set_ylabel("success / switch")
    ax[2].set_xlabel("episode")
    ax[2].legend(loc="lower left", fontsize=7)
    for a in ax:
        for c in changes:
            a.axvline(c, color="gray", ls="--", lw=0.5)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        fail("usage: tdswitch-plot-report DIR")
    root = argv[0]
    try:
        with open(os.path.join(root, "report.json")) as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"cannot read {root}/report.json: {e}")
    figs = os.path.join(root, "figures")
    os.makedirs(figs, exist_ok=True)
    spec = report.get("figures", {})

    fig, ax = plt.subplots(figsize=(8, 4))
    for run in report["hallway"]["pretrain"]["runs"]:
        curve = run.get("curve", [])
        if curve:
            ax.plot([c[0] for c in curve], [c[1] for c in curve], marker=".", label=f"seed {run['seed']}")
    ax.set_xlabel("episode")
    ax.set_ylabel("greedy success")
    ax.set_ylim(-0.05, 1.05)
    ax.legend(fontsize=7)
    ax.set_title("Hallway pretraining: greedy success at each checkpoint")
    fig.tight_layout()
    fig.savefig(os.path.join(figs, "pretrain.png"), dpi=90)
    plt.close(fig)

    if "fig4" in spec:
        cols, changes = load(os.path.join(root, spec["fig4"]["run"]), spec["fig4"]["agent"])
        name = spec["fig4"]["run"]
        three_panels(cols, changes, f"Fig. 4: switch training ({name}, {spec['fig4']['agent']})",
                     os.path.join(figs, "fig4.png"))
        n = int(cols["episode"][-1])
        lo, hi = (4500, 10000) if n >= 10000 else (n // 2, n)
        three_panels(cols, changes, f"Fig. 5: episodes {lo}-{hi} of Fig. 4", os.path.join(figs, "fig5.png"), lo, hi)
    if "fig6" in spec:
        cols, changes = load(os.path.join(root, spec["fig6"]["run"]), spec["fig6"]["agent"])
        three_panels(cols, changes, f"Fig. 6: learned switch on fig6 ({spec['fig6']['run']})",
                     os.path.join(figs, "fig6.png"))
    if "fig7" in spec:
        s = spec["fig7"]
        runs = {mode: load(os.path.join(root, s[mode]), s["agent"]) for mode in ("off", "on", "learned")}
        learned, changes = runs["learned"]
        draw_fig7(os.path.join(figs, "fig7.png"),
                  [("learning off", "tab:gray", runs["off"][0]), ("always on", "tab:green", runs["on"][0]),
                   ("learned switch", "tab:blue", learned)],
                  learned, changes, s["agent"], 50, f"Fig. 7: territory switch training ({s['learned']})", dpi=90)

if __name__ == "__main__":
    main()
