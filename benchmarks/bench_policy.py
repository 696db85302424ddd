"""Crash classifier speed on this machine's CPU: Algorithm 2 latency and training throughput.

    .venv/bin/python benchmarks/bench_policy.py [--threads 2] [--repeats 30]

On a machine whose cores other programs share, run it with OMP_WAIT_POLICY=PASSIVE: torch's OpenMP
threads otherwise spin for each other and a 2-thread step can take 30x longer.

`select_action` gets what the drone's camera gives (640x360 RGB in [0, 1], normalised as the
preprocessor does) for 1 and 8 environments: three crops per environment in one forward pass.
The controller's own share (Algorithm 2 on the probabilities) is timed apart. Training samples/s is
`forward` + backward + AdamW step on batches of 32 labelled frames, with augmentation on.
Backbones start from random weights (speed does not depend on them).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import torch

from lerobot.configs import FeatureType, PolicyFeature
from lerobot.utils.constants import ACTION, OBS_STATE

from lerobot_crash.policies.crash_classifier import CrashClassifierConfig, CrashClassifierPolicy

CAMERA = "observation.images.front"
FRAME = (3, 360, 640)  # the AR.Drone 2.0 front camera, channels first
CAMERA_PERIOD_MS = 1000 / 30
# (backbone, input size): the paper's AlexNet, and the faster backbones at full and at preset size.
CASES = [
    ("alexnet", (224, 224)),
    ("resnet18", (224, 224)),
    ("mobilenet_v3_small", (224, 224)),
    ("resnet18", (72, 72)),
    ("mobilenet_v3_small", (72, 72)),  # docs/policy.md's fast preset
]


def make_policy(backbone: str, input_size: tuple[int, int]) -> CrashClassifierPolicy:
    config = CrashClassifierConfig(
        device="cpu",
        backbone=backbone,
        pretrained_backbone_weights=None,
        input_size=input_size,
        input_features={
            CAMERA: PolicyFeature(FeatureType.VISUAL, FRAME),
            OBS_STATE: PolicyFeature(FeatureType.STATE, (11,)),
        },
        output_features={ACTION: PolicyFeature(FeatureType.ACTION, (4,))},
    )
    return CrashClassifierPolicy(config)


def timings_ms(fn, repeats: int) -> list[float]:
    fn()  # warm-up: allocations and oneDNN kernel selection
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append((time.perf_counter() - start) * 1000)
    return times


def median_ms(fn, repeats: int) -> float:
    return statistics.median(timings_ms(fn, repeats))


def bench_select_action(policy: CrashClassifierPolicy, n_envs: int, repeats: int) -> tuple[float, float]:
    """(median, fastest) ms: on shared cores the fastest call is what the CPU does when it is ours."""
    policy.eval()
    batch = {CAMERA: torch.rand(n_envs, *FRAME)}

    def step() -> None:
        with torch.inference_mode():
            policy.select_action(batch)

    policy.reset()
    times = timings_ms(step, repeats)
    return statistics.median(times), min(times)


def bench_controller(policy: CrashClassifierPolicy, n_envs: int, repeats: int) -> float:
    probabilities = torch.rand(n_envs, 3)
    policy.reset()
    with torch.inference_mode():
        return median_ms(lambda: policy.controller(probabilities), repeats * 10)


def bench_training(policy: CrashClassifierPolicy, batch_size: int, steps: int) -> float:
    policy.train()
    optimizer = torch.optim.AdamW(policy.parameters(), lr=1e-4)
    batch = {
        CAMERA: torch.randn(batch_size, *FRAME),
        "crash.label": torch.arange(batch_size) % 2,
    }

    def step() -> None:
        loss, _ = policy.forward(batch)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()

    return batch_size / (median_ms(step, steps) / 1000)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=2, help="torch intra-op threads (the drone PC's cores)")
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--train-steps", type=int, default=5)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    wait_policy = os.environ.get("OMP_WAIT_POLICY", "unset")
    print(f"torch {torch.__version__}, {args.threads} threads, OMP_WAIT_POLICY={wait_policy}, "
          f"camera frame {FRAME[2]}x{FRAME[1]}, load average {os.getloadavg()[0]:.1f}")
    print(
        f"{'backbone':<20}{'input':>9}{'act b=1 ms':>12}{'(fastest)':>11}{'act b=8 ms':>12}"
        f"{'ctrl b=8 ms':>13}{'train smp/s':>13}{'b=1 < 33 ms':>13}"
    )
    for backbone, input_size in CASES:
        policy = make_policy(backbone, input_size)
        one, one_fastest = bench_select_action(policy, 1, args.repeats)
        eight, _ = bench_select_action(policy, 8, max(5, args.repeats // 3))
        controller = bench_controller(policy, 8, args.repeats)
        train = bench_training(policy, 32, args.train_steps)
        size = f"{input_size[0]}x{input_size[1]}"
        print(
            f"{backbone:<20}{size:>9}{one:>12.1f}{one_fastest:>11.1f}{eight:>12.1f}{controller:>13.3f}"
            f"{train:>13.1f}{'yes' if one < CAMERA_PERIOD_MS else 'no':>13}"
        )


if __name__ == "__main__":
    main()
