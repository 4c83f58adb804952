"""Fig. 7 of the paper for the territory: one agent's (default: the defender's) TD standard deviation
and TD mean per episode with the learned switch against learning off on the same schedule and seeds,
and the switch state of the learned run. Environment changes are marked.

usage: tdswitch-plot-fig7 LEARNED_RUN OFF_RUN [--agent defender] [--out FILE.png] [--smooth N]
Errors: one line on stderr starting with "plot_fig7: ", exit 2.
"""
import argparse
import os

from .common import draw_fig7, fail, load

TOOL = "plot_fig7"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("learned")
    p.add_argument("off")
    p.add_argument("--agent", default="defender")
    p.add_argument("--out")
    p.add_argument("--smooth", type=int, default=50, help="moving average over N episodes (the signal is faint)")
    a = p.parse_args(argv)
    if a.smooth < 1:
        fail(TOOL, f"--smooth must be at least 1, got {a.smooth}")
    learned, changes = load(TOOL, a.learned, a.agent)
    off, _ = load(TOOL, a.off, a.agent)
    out = a.out or os.path.join(a.learned, "fig7.png")
    title = f"{os.path.basename(os.path.normpath(a.learned))} vs {os.path.basename(os.path.normpath(a.off))}"
    draw_fig7(out, [("learning off", "tab:gray", off), ("learned switch", "tab:blue", learned)], learned, changes,
              a.agent, a.smooth, title)
    print(out)


if __name__ == "__main__":
    main()
