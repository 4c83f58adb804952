"""The machine's own timing in the same run, from cyclictest, to judge the stack against (issue 23).

A timing test starts cyclictest on the deployment's CPU at the loop's period for the whole run:

    cyclictest -q --default-system -a CPU -i PERIOD_US -D MAX_S --spike=1 --spike-nodes=N --json=J

and stops it with SIGINT at the end (from a new session: see common.sh). --spike=1 lists every wake-up later than 1 us as
"T: 0 Spike: LAT: TS: WAKEUP", LAT in us and WAKEUP in us of CLOCK_MONOTONIC (cyclictest's default
clock); the plant's summary.json keeps its misses in ns of CLOCK_MONOTONIC too, so the two align
with no offset to estimate. The json's cycle count covers the wake-ups of 1 us or less (latency 0
here).

Rules (the issue's):
  - a miss of the plant counts as the machine's only if cyclictest saw a wake-up at least as late
    within one period of it; every other miss is the stack's. "As late": for a missed deadline, the
    delay the command needed to miss (the time it had, minus the run's median round trip); for a
    missed period, the plant's own lateness;
  - the round trip is judged by what it adds over the machine's wake-up latency of the same run.
"""
import json
import re
import sys

SPIKE = re.compile(r"^T:\s*\d+\s+Spike:\s+(\d+):\s+TS:\s+(\d+)\s*$")


class Baseline:
    def __init__(self, text, json_path):
        self.wakeups = []  # (wake-up time in ns, latency in ns), in time order
        for line in text.splitlines():
            m = SPIKE.match(line)
            if m:
                self.wakeups.append((int(m.group(2)) * 1000, int(m.group(1)) * 1000))
        self.wakeups.sort()
        cycles = json.load(open(json_path))["thread"]["0"]["cycles"]
        # The last wake-up may be listed as a spike before the cycle count took it in.
        if cycles + 2 < len(self.wakeups):
            raise ValueError("cyclictest: %d cycles but %d spikes" % (cycles, len(self.wakeups)))
        cycles = max(cycles, len(self.wakeups))
        self.cycles = cycles
        lat = sorted([0] * (cycles - len(self.wakeups)) + [l for _, l in self.wakeups])
        if not lat:
            raise ValueError("cyclictest recorded no wake-up")
        self.sorted = lat

    def percentile_ns(self, q):  # nearest rank, as the plant's TimingSeries
        i = max(0, min(len(self.sorted) - 1, int(-(-q * len(self.sorted) // 1)) - 1))
        return self.sorted[i]

    def explains(self, at_ns, late_ns, period_ns):
        """Whether a wake-up at least late_ns late happened within one period of at_ns."""
        return any(abs(t - at_ns) <= period_ns and l >= late_ns for t, l in self.wakeups)

    def lost_periods(self, start_ns, end_ns, period_ns):
        """The periods in [start, end] the machine itself lost: a wake-up L late covers L / period
        periods in which a loop on this CPU could not have run (cyclictest skips them too)."""
        return sum(l // period_ns for t, l in self.wakeups if start_ns <= t <= end_ns)


def load(out_path, json_path):
    return Baseline(open(out_path).read(), json_path)


def split_misses(summary, base):
    """The plant's misses (summary.json realtime.misses) as (machine's, stack's)."""
    r = summary["realtime"]
    period = int(round(r["period_s"] * 1e9))
    rt_median = int(r["round_trip_median_us"] * 1e3)
    machine, stack = [], []
    for m in r["misses"]:
        late = m["span_ns"] - rt_median if m["kind"] == "deadline" else m["span_ns"]
        (machine if base.explains(m["at_ns"], late, period) else stack).append(m)
    return machine, stack


if __name__ == "__main__":  # a look at one cyclictest run: FILE JSON
    b = load(sys.argv[1], sys.argv[2])
    print("%d wake-ups, median %.0f us, p99 %.0f us, max %.0f us" % (
        b.cycles, b.percentile_ns(0.5) / 1e3, b.percentile_ns(0.99) / 1e3, b.sorted[-1] / 1e3))
