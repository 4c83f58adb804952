"""Shared fixtures: the tdswitch executable of the build (TDSWITCH_BIN, set by ctest), and a small
pretrained LLP and trained HLP per game, made once per session by `tdswitch run`."""
import os
import pathlib
import subprocess

import pytest

BIN = pathlib.Path(os.environ.get("TDSWITCH_BIN", pathlib.Path(__file__).resolve().parents[2] / "build" / "bin"))
ROOT = pathlib.Path(__file__).resolve().parents[2]


def tdswitch(*args, timeout=600):
    """Runs the tdswitch executable; returns its CompletedProcess (check=True)."""
    exe = BIN / "tdswitch"
    if not exe.is_file():
        pytest.skip(f"no tdswitch executable at {exe} (set TDSWITCH_BIN)")
    return subprocess.run([str(exe), *map(str, args)], check=True, capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="session")
def policies(tmp_path_factory):
    """{game: (llp.tdp, hlp.tdp)}: a short pretraining and switch training of each game."""
    root = tmp_path_factory.mktemp("policies")
    out = {}
    for game, pre, train in (("hallway", 150, 40), ("territory", 150, 40)):
        tdswitch("run", f"{game}-pretrain", "--out", root / f"{game}-pretrain", "--episodes", pre, "--seed", 3, "--quiet")
        llp = root / f"{game}-pretrain" / "policies" / "llp.tdp"
        tdswitch("run", f"{game}-switch-train", "--out", root / f"{game}-switch", "--episodes", train, "--seed", 3,
                 "--llp", llp, "--set", "switch_train.validate_every=0", "--quiet")
        out[game] = (llp, root / f"{game}-switch" / "policies" / "hlp.tdp")
    return out
