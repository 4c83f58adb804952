"""Plot one tdswitch run the way the paper's Fig. 4/6 does.

Usage: plot_run.py RUN_DIR [--agent NAME|all] [--out FILE.png] [--title T]

Reads RUN_DIR/episodes.csv (one row per episode and agent) and draws three
stacked panels sharing the episode axis:
  (a) standard deviation of the TDs of each episode,
  (b) mean of the TDs of each episode (with a thin zero line),
  (c) success ratio over the last 100 episodes (blue line) and the switch
      state as red points at 1 (learning on) and 0 (learning off).
For a territory run (outcome holds invader_win / defender_win) panel (c)
shows the invader's win ratio over the last 100 episodes instead.
Every environment change (an episode whose environment columns differ from
the previous episode's) gets a dashed vertical line in every panel and a
label with the new values in panel (a).

The environment columns are all columns between success_ratio and
hlp_output, whatever their names.

--agent defaults to the first agent in the file; --agent all writes one
figure per agent, RUN_DIR/plot_<agent>.png (or FILE_<agent>.png with --out).
Default output: RUN_DIR/plot.png.  Errors: one line on stderr starting with
"plot_run: ", exit code 2.
"""

import argparse
import csv
import math
import os
import sys


WINDOW = 100  # episodes in the success / win ratio window (kSuccessWindow)
REQUIRED = ["episode", "agent", "learning_on", "td_mean", "td_std", "outcome",
            "success_ratio", "hlp_output"]
ABBREV = {"mass": "m", "friction": "b"}
TERRITORY_OUTCOMES = {"invader_win", "defender_win"}


class PlotError(Exception):
    pass


def fail(message):
    sys.stderr.write("plot_run: %s\n" % " ".join(str(message).split()))
    sys.exit(2)


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, like every other error
        fail("%s (usage: plot_run.py RUN_DIR [--agent NAME|all] [--out FILE.png] "
             "[--title T])" % message)


def parse_float(text, where):
    t = text.strip()
    if t == "" or t.lower() in ("nan", "-nan", "na", "none"):
        return math.nan
    try:
        return float(t)
    except ValueError:
        raise PlotError("%s: not a number: %r" % (where, text))


def parse_bool(text, where):
    t = text.strip().lower()
    if t in ("1", "true", "on", "yes"):
        return True
    if t in ("0", "false", "off", "no", ""):
        return False
    try:
        return float(t) != 0.0
    except ValueError:
        raise PlotError("%s: not a boolean: %r" % (where, text))


def env_value(text):
    """Numbers compare and print as numbers, anything else as text."""
    t = text.strip()
    try:
        return float(t)
    except ValueError:
        return t


def format_value(v):
    if isinstance(v, float):
        return "%g" % v
    return v


def read_run(path):
    """Returns (env_columns, {agent: rows}, agent order). Each row is a dict."""
    if not os.path.isfile(path):
        raise PlotError("no episodes file: %s" % path)
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None or not any(h.strip() for h in header):
            raise PlotError("empty file: %s" % path)
        header = [h.strip() for h in header]
        missing = [c for c in REQUIRED if c not in header]
        if missing:
            raise PlotError("%s: missing required column(s): %s" % (path, ", ".join(missing)))
        col = {name: i for i, name in enumerate(header)}
        lo, hi = col["success_ratio"], col["hlp_output"]
        if hi < lo:
            raise PlotError("%s: column hlp_output comes before success_ratio" % path)
        env_cols = header[lo + 1:hi]

        by_agent = {}
        order = []
        for line_no, fields in enumerate(reader, start=2):
            if not fields or all(not x.strip() for x in fields):
                continue
            if len(fields) < len(header):
                raise PlotError("%s:%d: %d fields, header has %d"
                                % (path, line_no, len(fields), len(header)))
            where = "%s:%d" % (path, line_no)
            agent = fields[col["agent"]].strip()
            try:
                episode = int(float(fields[col["episode"]]))
            except ValueError:
                raise PlotError("%s: bad episode number: %r" % (where, fields[col["episode"]]))
            row = {
                "episode": episode,
                "learning_on": parse_bool(fields[col["learning_on"]], where),
                "td_mean": parse_float(fields[col["td_mean"]], where),
                "td_std": parse_float(fields[col["td_std"]], where),
                "success_ratio": parse_float(fields[col["success_ratio"]], where),
                "outcome": fields[col["outcome"]].strip(),
                "env": tuple(env_value(fields[col[c]]) for c in env_cols),
            }
            if agent not in by_agent:
                by_agent[agent] = []
                order.append(agent)
            by_agent[agent].append(row)
    if not order:
        raise PlotError("empty file (header only): %s" % path)
    for rows in by_agent.values():
        rows.sort(key=lambda r: r["episode"])
    return env_cols, by_agent, order


def environment_changes(rows):
    """[(episode, env tuple)] for the first episode and every change after it."""
    changes = []
    prev = None
    for r in rows:
        if prev is None or r["env"] != prev:
            changes.append((r["episode"], r["env"]))
        prev = r["env"]
    return changes


def env_label(env_cols, env):
    return " ".join("%s=%s" % (ABBREV.get(c, c), format_value(v)) for c, v in zip(env_cols, env))


def windowed_ratio(flags, window=WINDOW):
    out = []
    total = 0
    for i, f in enumerate(flags):
        total += 1 if f else 0
        if i >= window:
            total -= 1 if flags[i - window] else 0
        out.append(total / min(i + 1, window))
    return out


def plot_agent(run_name, agent, rows, env_cols, out_path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.transforms as mtransforms

    ep = [r["episode"] for r in rows]
    td_std = [r["td_std"] for r in rows]
    td_mean = [r["td_mean"] for r in rows]
    on = [r["learning_on"] for r in rows]
    territory = any(r["outcome"] in TERRITORY_OUTCOMES for r in rows)
    if territory:
        ratio = windowed_ratio([r["outcome"] == "invader_win" for r in rows])
        ratio_label = "invader win ratio (last %d)" % WINDOW
    else:
        ratio = [r["success_ratio"] for r in rows]
        ratio_label = "success ratio (last %d)" % WINDOW

    fig, (ax_a, ax_b, ax_c) = plt.subplots(3, 1, sharex=True, figsize=(10, 8), dpi=110)
    fig.suptitle(title, fontsize=11)

    ax_a.scatter(ep, td_std, s=1, c="tab:blue", linewidths=0, rasterized=True)
    ax_a.set_ylabel("TD std")
    ax_a.set_title("(a) standard deviation of TD per episode, agent %s" % agent, fontsize=9, loc="left")

    ax_b.axhline(0.0, color="black", linewidth=0.5, zorder=0)
    ax_b.scatter(ep, td_mean, s=1, c="tab:blue", linewidths=0, rasterized=True)
    ax_b.set_ylabel("TD mean")
    ax_b.set_title("(b) mean of TD per episode", fontsize=9, loc="left")

    ep_on = [e for e, o in zip(ep, on) if o]
    ep_off = [e for e, o in zip(ep, on) if not o]
    # The switch points go over the ratio line, which sits at 1 most of the time.
    ax_c.plot(ep, ratio, color="tab:blue", linewidth=0.8, label=ratio_label, zorder=2,
              rasterized=len(ep) > 5000)
    ax_c.scatter(ep_off, [0.0] * len(ep_off), s=2, c="red", linewidths=0, rasterized=True, zorder=3)
    ax_c.scatter(ep_on, [1.0] * len(ep_on), s=2, c="red", linewidths=0, rasterized=True, zorder=3,
                 label="switch: learning on (1) / off (0)")
    ax_c.set_ylim(-0.08, 1.08)
    ax_c.set_yticks([0.0, 0.25, 0.5, 0.75, 1.0])
    ax_c.set_ylabel("ratio / switch")
    ax_c.set_xlabel("episode")
    ax_c.set_title("(c) %s and switch state (%d learning episodes)" % (ratio_label, len(ep_on)),
                   fontsize=9, loc="left")
    ax_c.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2, fontsize=7, markerscale=4,
                frameon=False, borderaxespad=0.2)

    # Environment: the first one as a label only, every change as a dashed line plus a label.
    changes = environment_changes(rows)
    n_changes = len(changes) - 1
    vertical = n_changes > 8
    fontsize = 7 if n_changes <= 20 else 5
    trans = mtransforms.blended_transform_factory(ax_a.transData, ax_a.transAxes)
    for i, (e, env) in enumerate(changes):
        if i > 0:
            for ax in (ax_a, ax_b, ax_c):
                ax.axvline(e, color="gray", linestyle="--", linewidth=0.6, zorder=0)
        if not env_cols:
            continue
        label = env_label(env_cols, env)
        if vertical:
            ax_a.text(e, 0.98, " " + label, transform=trans, rotation=90, fontsize=fontsize,
                      va="top", ha="right", color="dimgray", clip_on=True)
        else:
            y = 0.97 - 0.09 * (i % 2)  # stagger neighbours so they don't collide
            ax_a.text(e, y, " " + label, transform=trans, fontsize=fontsize, va="top", ha="left",
                      color="dimgray", clip_on=True)
    if env_cols:
        lo, hi = ax_a.get_ylim()  # headroom for the labels
        ax_a.set_ylim(lo, hi + (hi - lo) * (0.45 if vertical else 0.25))

    if ep:
        ax_c.set_xlim(ep[0] - 0.5, ep[-1] + 0.5)
    for ax in (ax_a, ax_b, ax_c):
        ax.tick_params(labelsize=8)
        ax.grid(True, linewidth=0.3, alpha=0.5)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.savefig(out_path, dpi=110)
    plt.close(fig)


def per_agent_path(out, agent):
    root, ext = os.path.splitext(out)
    return "%s_%s%s" % (root, agent, ext or ".png")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    p = Parser(prog="plot_run.py", description="Plot a tdswitch run (paper Fig. 4/6 layout).")
    p.add_argument("run_dir", metavar="RUN_DIR")
    p.add_argument("--agent", help="agent to plot (default: the first in the file), or 'all'")
    p.add_argument("--out", help="output PNG (default RUN_DIR/plot.png; with --agent all, "
                                 "FILE_<agent>.png)")
    p.add_argument("--title", help="figure title (default: run dir name and agent)")
    args = p.parse_args(argv)

    run_dir = args.run_dir
    csv_path = os.path.join(run_dir, "episodes.csv")
    try:
        env_cols, by_agent, order = read_run(csv_path)
        if args.agent is None:
            agents = [order[0]]
        elif args.agent == "all":
            agents = list(order)
        elif args.agent in by_agent:
            agents = [args.agent]
        else:
            raise PlotError("unknown agent %r; known agents: %s" % (args.agent, ", ".join(order)))

        run_name = os.path.basename(os.path.normpath(os.path.abspath(run_dir)))
        for agent in agents:
            if args.agent == "all":
                out = per_agent_path(args.out, agent) if args.out else \
                    os.path.join(run_dir, "plot_%s.png" % agent)
            else:
                out = args.out or os.path.join(run_dir, "plot.png")
            title = args.title if args.title is not None else "%s - agent %s" % (run_name, agent)
            try:
                plot_agent(run_name, agent, by_agent[agent], env_cols, out, title)
            except OSError as e:
                raise PlotError("cannot write %s: %s" % (out, e.strerror or e))
            print(out)
    except PlotError as e:
        fail(e)
    except (csv.Error, UnicodeDecodeError) as e:
        fail("%s: unreadable CSV: %s" % (csv_path, e))
    except OSError as e:
        fail("%s: %s" % (getattr(e, "filename", None) or csv_path, e.strerror or e))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
