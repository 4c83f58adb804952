#!/usr/bin/python3
"""The Python package's speed rows (bench/run_bench.py runs this with TDSWITCH_PYTHON): agent-steps
per second of hallway-deploy played four ways in the same run, with the same LLP, HLP and seed:
  the C++ loop (`tdswitch run`, in process), the Python dict loop (examples/python/deploy_loop.py:
  one call per agent per step, dicts), the batched Python loop (one array of all agents' actions per
  step), and tdswitch.run from Python against the executable; and a user's game in Python
  (examples/python/cart_game.py) played by the C++ episode driver with the FACL LLP (tdswitch.run
  pretrain, learning on every episode: the game's methods are the Python part of each step).

  PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py BUILD_BIN LLP HLP [EPISODES]

Prints one JSON object. Nothing is judged here."""
import importlib.util
import json
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

import tdswitch

ROOT = pathlib.Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("deploy_loop", ROOT / "examples" / "python" / "deploy_loop.py")
deploy_loop = importlib.util.module_from_spec(spec)
spec.loader.exec_module(deploy_loop)
spec = importlib.util.spec_from_file_location("cart_game", ROOT / "examples" / "python" / "cart_game.py")
cart_game = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cart_game)
SEED = 1


def agent_steps(csv):
    rows = pathlib.Path(csv).read_text().splitlines()[1:]
    return sum(int(r.split(",")[7]) for r in rows)


def batched(llp_file, hlp_file, episodes):
    config = tdswitch.make_config("hallway", seed=SEED, episodes=episodes)
    env = tdswitch.ParallelEnv(config=config)
    llp = tdswitch.LLP(config=config, file=llp_file)
    switch = tdswitch.Switch(config=config, hlp=hlp_file, calibration=tdswitch.calibrate(llp))
    names = env.possible_agents
    decisions, steps_total = switch.first_decisions(), 0
    started = time.perf_counter()
    zeros = np.zeros(len(names))
    for episode in range(1, episodes + 1):
        obs = env.reset_batch(seed=SEED if episode == 1 else None)
        llp.start_all({n: decisions[n].learning_on for n in names})
        actions, over, steps = llp.observe_all(obs, zeros, "first"), False, 0
        while not over:
            obs, rewards, terminated, truncated = env.step_batch(actions)
            over, steps = terminated or truncated, steps + 1
            actions = llp.observe_all(obs, rewards, "terminal" if terminated else "timeout" if truncated else "running")
        td = {n: llp[n].td_summary() for n in names}
        learning = {n: decisions[n].learning_on for n in names}
        success = {n: env.succeeded(n) for n in names}
        decisions = switch.decide(tdswitch.EpisodeResult(episode, td, learning, success, env.outcome, steps, env.period_ends))
        steps_total += steps * len(names)
    return steps_total / (time.perf_counter() - started)


def user_game(tmp, episodes):
    """agent-steps/s of the cart (a Python class) under the C++ driver: tdswitch.run pretrain."""
    run = tdswitch.run("pretrain", tmp / "cart", game=cart_game.CartGame(), episodes=episodes, seed=SEED, quiet=True,
                       set={"pretrain.checkpoint_every": 0, "pretrain.eval_episodes": 0})
    return run.summary["agent_steps_per_s"]


def main():
    bin_dir, llp, hlp = sys.argv[1:4]
    episodes = int(sys.argv[4]) if len(sys.argv) > 4 else 200
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="tdswitch-pybench."))
    common = ["--episodes", str(episodes), "--seed", str(SEED), "--llp", llp, "--hlp", hlp, "--quiet"]
    ratios, exe_rates = [], []
    for i in range(3):  # alternated pairs: the executable, then tdswitch.run in this process
        subprocess.run([f"{bin_dir}/tdswitch", "run", "hallway-deploy", "--out", str(tmp / f"exe{i}"), *common], check=True)
        exe_rates.append(json.loads((tmp / f"exe{i}" / "summary.json").read_text())["agent_steps_per_s"])
        run = tdswitch.run("hallway-deploy", tmp / f"py-run{i}", seed=SEED, episodes=episodes, llp=llp, hlp=hlp,
                           quiet=True)
        ratios.append(run.summary["agent_steps_per_s"] / exe_rates[-1])
    started = time.perf_counter()
    csv = deploy_loop.deploy("hallway", llp, hlp, tmp / "dict", episodes, seed=SEED)
    dict_wall = time.perf_counter() - started  # includes the calibration, as the C++ run's wall time does not
    dict_rate = agent_steps(csv) / dict_wall
    batch_rate = batched(llp, hlp, episodes)
    cpp = float(np.median(exe_rates))
    print(json.dumps({
        "episodes": episodes, "cpp_loop_agent_steps_per_s": cpp,
        "python_dict_agent_steps_per_s": dict_rate, "python_dict_over_cpp": dict_rate / cpp,
        "python_batched_agent_steps_per_s": batch_rate, "python_batched_over_cpp": batch_rate / cpp,
        "tdswitch_run_over_executable": float(np.median(ratios)), "tdswitch_run_over_executable_pairs": ratios,
        "user_game_agent_steps_per_s": user_game(tmp, 4 * episodes)}))


if __name__ == "__main__":
    main()
