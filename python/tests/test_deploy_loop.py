"""The key test of the binding: a plain Python loop of environment + LLP agents + switch
(examples/python/deploy_loop.py) writes the episodes.csv of `tdswitch run <game>-deploy` with the
same seed and files, byte for byte: the same TDs, decisions, rewards and outcomes."""
import filecmp
import importlib.util
import pathlib

import pytest

from conftest import ROOT, tdswitch

spec = importlib.util.spec_from_file_location("deploy_loop", ROOT / "examples" / "python" / "deploy_loop.py")
deploy_loop = importlib.util.module_from_spec(spec)
spec.loader.exec_module(deploy_loop)

RANDOM = {"env.schedule": "random", "env.change_every": 10}
# game, episodes, seed, settings, whether both decisions must occur: the deploy schedule, and a
# random one with changes inside the run, for the learned switch and modes that decide both ways.
CASES = [
    ("hallway", 30, 5, {}),
    ("hallway", 45, 7, {"env.schedule": "random", "env.change_every": 15}),
    ("hallway", 40, 2, dict(RANDOM, **{"switch.mode": "success-threshold"})),
    ("hallway", 40, 4, dict(RANDOM, **{"switch.mode": "cusum"})),
    ("hallway", 60, 4, dict(RANDOM, **{"switch.mode": "oracle", "switch.oracle_span": 4})),
    ("hallway", 60, 4, dict(RANDOM, **{"switch.mode": "threshold", "switch.threshold": 0.004})),
    ("territory", 30, 5, {}),
    ("territory", 45, 7, {"env.schedule": "random", "env.change_every": 15}),
    ("territory", 60, 4, dict(RANDOM, **{"switch.mode": "oracle", "switch.oracle_span": 4})),
]
BOTH_WAYS = {"oracle", "threshold"}


def first_difference(a, b):
    la, lb = pathlib.Path(a).read_text().splitlines(), pathlib.Path(b).read_text().splitlines()
    for i, (x, y) in enumerate(zip(la, lb)):
        if x != y:
            return f"line {i + 1}:\n  C++    {x}\n  Python {y}"
    return f"{len(la)} lines (C++) against {len(lb)} (Python)"


@pytest.mark.parametrize("game,episodes,seed,settings", CASES)
def test_python_loop_writes_the_runs_episodes_csv(policies, tmp_path, game, episodes, seed, settings):
    llp, hlp = policies[game]
    cpp = tmp_path / "cpp"
    sets = [a for k, v in settings.items() for a in ("--set", f"{k}={v}")]
    tdswitch("run", f"{game}-deploy", "--out", cpp, "--episodes", episodes, "--seed", seed, "--llp", llp, "--hlp", hlp,
             "--quiet", *sets)
    py_csv = deploy_loop.deploy(game, llp, hlp, tmp_path / "py", episodes, seed=seed, set=settings)
    cpp_csv = cpp / "episodes.csv"
    same = filecmp.cmp(cpp_csv, py_csv, shallow=False)
    rows = len(cpp_csv.read_text().splitlines()) - 1
    learning = sum(line.split(",")[2] == "1" for line in cpp_csv.read_text().splitlines()[1:])
    print(f"\n{game} seed {seed} {settings or 'deploy schedule'}: {rows} rows, {learning} learning; "
          f"byte-identical: {same}")
    assert same, first_difference(cpp_csv, py_csv)
    if settings.get("switch.mode") in BOTH_WAYS:
        assert 0 < learning < rows, "this case is meant to switch both ways"
