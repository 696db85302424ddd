"""What the paper's evaluation costs on this machine: env steps, each method's policy, lerobot-eval's start.

    .venv/bin/python benchmarks/bench_eval.py [--steps 200] [--threads 1]

Per 10 Hz control step of crash_indoor (200 Hz physics and one 128 x 72 frame) on one core, and per
`select_action` of each Table 1 method for a batch of 5 drones (lerobot-eval's batch), with random
weights for the learned ones (speed does not depend on them) at the demo's presets. Then the start-up
of one `lerobot-eval` process, and from all of it the worst case of a full benchmark (every run
flying its whole 300 s battery: 3000 steps) and of the demo's, with 2 jobs side by side.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from lerobot.configs import FeatureType, PolicyFeature
from lerobot.envs.utils import preprocess_observation

from lerobot_crash.envs.crash_indoor import CrashIndoorEnv
from lerobot_crash.policies.best_straight import BestStraightConfig, BestStraightPolicy
from lerobot_crash.policies.crash_classifier import CrashClassifierConfig, CrashClassifierPolicy
from lerobot_crash.policies.depth_prediction import DepthPredictionConfig, DepthPredictionPolicy
from lerobot_crash.policies.depth_prediction.configuration_depth_prediction import DEPTH_KEY
from lerobot_crash.policies.map_oracle import MapOracleConfig, MapOraclePolicy

BATCH = 5
CAMERA = "observation.images.front"
INPUTS = {
    CAMERA: PolicyFeature(FeatureType.VISUAL, (3, 72, 128)),
    "observation.state": PolicyFeature(FeatureType.STATE, (11,)),
    "observation.environment_state": PolicyFeature(FeatureType.ENV, (4,)),
}
ACTION = {"action": PolicyFeature(FeatureType.ACTION, (4,))}
WORLDS = 6
RUNS = 5
BATTERY_STEPS = 3000


def env_step_ms(steps: int) -> tuple[float, dict]:
    env = CrashIndoorEnv("nsh_entrance")  # the most cluttered test world
    obs, _ = env.reset(seed=0)
    batch_obs = None
    start = time.perf_counter()
    for k in range(steps):
        obs, _, terminated, truncated, _ = env.step(np.array([0.2, 0.0, 0.0, 0.3 * np.sin(k / 20)], np.float32))
        if terminated or truncated:
            obs, _ = env.reset(seed=k)
        batch_obs = obs
    elapsed = (time.perf_counter() - start) / steps * 1000
    env.close()
    stacked = {"pixels": {"front": np.stack([batch_obs["pixels"]["front"]] * BATCH)},
               "agent_pos": np.stack([batch_obs["agent_pos"]] * BATCH),
               "environment_state": np.stack([batch_obs["environment_state"]] * BATCH)}
    batch = preprocess_observation(stacked)
    batch["task"] = ["nsh_entrance"] * BATCH
    return elapsed, batch


def policy_ms(policy, batch: dict, repeats: int) -> float:
    policy.eval()
    policy.reset()
    policy.select_action(batch)  # warm-up: plans, heading search, kernel selection
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        policy.select_action(batch)
        times.append((time.perf_counter() - start) * 1000)
    return statistics.median(times)


def lerobot_eval_start_s(policy: BestStraightPolicy) -> float:
    """Wall time of a lerobot-eval that flies one 0.1 s run: its imports, env and policy set-up."""
    from lerobot.policies.factory import make_pre_post_processors

    with tempfile.TemporaryDirectory() as folder:
        checkpoint = Path(folder) / "policy"
        policy.save_pretrained(checkpoint)
        for pipeline in make_pre_post_processors(policy.config):
            pipeline.save_pretrained(checkpoint)
        start = time.perf_counter()
        subprocess.run([str(Path(sys.executable).with_name("lerobot-eval")), f"--policy.path={checkpoint}",
                        "--policy.device=cpu", "--env.type=crash_indoor", "--env.task=hallway", "--env.battery_s=0.1",
                        "--eval.n_episodes=1", "--eval.batch_size=1", f"--output_dir={folder}/eval"],
                       check=True, capture_output=True)
        return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=200, help="env steps to time")
    parser.add_argument("--repeats", type=int, default=20, help="select_action calls to time per method")
    parser.add_argument("--threads", type=int, default=1, help="torch threads (the benchmark runs its jobs with 1)")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    step_ms, batch = env_step_ms(args.steps)
    print(f"crash_indoor step (physics + 128x72 frame), one drone: {step_ms:.2f} ms ({1000 / step_ms:.0f} steps/s)")
    policies = {
        "best_straight": BestStraightPolicy(BestStraightConfig(device="cpu", input_features=dict(INPUTS),
                                                               output_features=dict(ACTION))),
        "depth_prediction": DepthPredictionPolicy(DepthPredictionConfig(
            device="cpu", input_features={CAMERA: INPUTS[CAMERA], DEPTH_KEY: PolicyFeature(FeatureType.VISUAL, (1, 36, 64))},
            output_features=dict(ACTION))),
        "crash_classifier": CrashClassifierPolicy(CrashClassifierConfig(
            device="cpu", backbone="mobilenet_v3_small", pretrained_backbone_weights=None, input_size=(72, 72),
            input_features={CAMERA: INPUTS[CAMERA]}, output_features=dict(ACTION))),
        "map_oracle": MapOraclePolicy(MapOracleConfig(device="cpu", input_features=dict(INPUTS),
                                                      output_features=dict(ACTION))),
    }
    per_run_s = {}
    for name, policy in policies.items():
        ms = policy_ms(policy, batch, args.repeats)
        # One lerobot-eval batch: 5 envs stepped in turn, one select_action for all of them.
        per_step = BATCH * step_ms + ms
        per_run_s[name] = per_step * BATTERY_STEPS / 1000
        print(f"{name:>17}: select_action for {BATCH} drones {ms:6.2f} ms; a batch step {per_step:6.1f} ms; "
              f"a world's 5 full-battery runs {per_run_s[name]:5.0f} s")
    start_s = lerobot_eval_start_s(policies["best_straight"])
    print(f"lerobot-eval start-up (imports, env, policy): {start_s:.1f} s")
    jobs = WORLDS * len(policies)
    worst = sum(WORLDS * (s + start_s) for s in per_run_s.values())
    print(f"full benchmark ({len(policies)} methods x {WORLDS} worlds x {RUNS} runs), every run flying its whole "
          f"battery: {worst / 60:.0f} CPU-min, {worst / 2 / 60:.0f} min with 2 jobs ({jobs} lerobot-eval jobs)")


if __name__ == "__main__":
    main()
