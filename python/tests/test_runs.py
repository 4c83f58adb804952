"""Runs from Python: tdswitch.run on the code path of `tdswitch run` (the same outputs), read_run,
evaluate, and a user's own switch in tdswitch.run and in the Python loop."""
import filecmp
import importlib.util
import json

import numpy as np
import pytest

import tdswitch
from conftest import ROOT, tdswitch as tdswitch_exe

spec = importlib.util.spec_from_file_location("deploy_loop", ROOT / "examples" / "python" / "deploy_loop.py")
deploy_loop = importlib.util.module_from_spec(spec)
spec.loader.exec_module(deploy_loop)

SETTINGS = {"env.schedule": "random", "env.change_every": 10}


class LearnAfterChanges:
    """A user's switch: learning on for the `span` episodes after each scheduled change, and
    whenever an episode failed after a change; reward -1 for each learning episode."""

    def __init__(self, agents, span=3):
        self.agents, self.span, self.left = agents, span, 0

    def first_decisions(self):
        return {a: tdswitch.Decision(False) for a in self.agents}

    def decide(self, result):
        if result.period_ends:
            self.left = self.span
        on = self.left > 0
        self.left = max(0, self.left - 1)
        return {a: tdswitch.Decision(on, float(self.left), -1.0 if result.learning[a] else 0.0) for a in self.agents}


class Raises(LearnAfterChanges):
    def decide(self, result):
        if result.episode == 7:
            raise RuntimeError("user switch failed at episode 7")
        return super().decide(result)


def test_run_is_tdswitch_run(policies, tmp_path):
    llp, hlp = policies["hallway"]
    tdswitch_exe("run", "hallway-deploy", "--out", tmp_path / "exe", "--episodes", 30, "--seed", 4, "--llp", llp,
                 "--hlp", hlp, "--quiet", *[x for k, v in SETTINGS.items() for x in ("--set", f"{k}={v}")])
    run = tdswitch.run("hallway-deploy", tmp_path / "py", seed=4, episodes=30, set=SETTINGS, llp=llp, hlp=hlp, quiet=True)
    assert filecmp.cmp(tmp_path / "exe" / "episodes.csv", tmp_path / "py" / "episodes.csv", shallow=False)
    assert filecmp.cmp(tmp_path / "exe" / "policies" / "llp.tdp", tmp_path / "py" / "policies" / "llp.tdp", shallow=False)
    assert run.summary["experiment"] == "hallway-deploy" and run.summary["episodes"] == 30
    arrays = tdswitch.read_run(tmp_path / "py", pandas=False).episodes
    assert arrays["td_std"].dtype == np.float64 and len(arrays["episode"]) == 60
    assert set(arrays["agent"]) == {"sharon", "diana"}
    frame = run.episodes  # pandas is installed here (python3-pandas)
    assert list(frame.columns[:3]) == ["episode", "agent", "learning_on"] and len(frame) == 60


def test_user_switch_in_run_and_in_the_python_loop(policies, tmp_path):
    llp, hlp = policies["hallway"]
    agents = ["diana", "sharon"]
    run = tdswitch.run("hallway-deploy", tmp_path / "run", seed=4, episodes=30, set=SETTINGS, llp=llp,
                       switch=LearnAfterChanges(agents), quiet=True)
    e = run.episodes
    learning = sorted(set(e.episode[e.learning_on == 1]))
    assert learning == [11, 12, 13, 21, 22, 23], learning  # changes at 11 and 21
    # The same switch in the Python loop of examples/python/deploy_loop.py: the same file.
    csv = deploy_loop.deploy("hallway", llp, hlp, tmp_path / "loop", 30, seed=4, set=SETTINGS,
                             switch=LearnAfterChanges(agents))
    assert filecmp.cmp(tmp_path / "run" / "episodes.csv", csv, shallow=False)


def test_user_switch_that_raises_stops_the_run_and_keeps_what_it_wrote(policies, tmp_path):
    llp, _ = policies["hallway"]
    with pytest.raises(RuntimeError, match="user switch failed at episode 7"):
        tdswitch.run("hallway-deploy", tmp_path / "r", seed=4, episodes=30, set=SETTINGS, llp=llp,
                     switch=Raises(["diana", "sharon"]), quiet=True)
    rows = (tmp_path / "r" / "episodes.csv").read_text().splitlines()
    assert len(rows) == 1 + 6 * 2, "the six episodes before the failing decision stay written"
    assert json.loads((tmp_path / "r" / "run.json").read_text())["status"] == "failed"
    print(f"\nuser switch raised at episode 7: the run stopped, {len(rows) - 1} rows kept, run.json failed")


def test_bad_runs():
    with pytest.raises(TypeError, match="first_decisions"):
        tdswitch.run("hallway-deploy", "/tmp/never", llp="x", switch=object())
    with pytest.raises(ValueError, match="experiment"):
        tdswitch.run("hallway-sideways", "/tmp/never")


def test_evaluate(policies, tmp_path):
    llp, hlp = policies["hallway"]
    table = tdswitch.evaluate(tmp_path / "ev", llp, hlps=[hlp], seeds=[1], modes=["off", "learned"], episodes=20,
                              quiet=True)
    assert isinstance(table, dict) and (tmp_path / "ev" / "evaluation.md").is_file()


def test_run_releases_the_gil(policies, tmp_path):
    import threading
    import time

    llp, hlp = policies["hallway"]
    done = threading.Event()
    ticks = 0

    def body():
        tdswitch.run("hallway-deploy", tmp_path / "g", seed=4, episodes=40, llp=llp, hlp=hlp, quiet=True)
        done.set()

    worker = threading.Thread(target=body)
    worker.start()
    deadline = time.monotonic() + 300
    while not done.is_set() and time.monotonic() < deadline:
        ticks += 1
        time.sleep(0.001)
    worker.join(timeout=300)
    assert done.is_set() and ticks > 10, f"the main thread ran {ticks} times during the run"
