"""A tiny crash dataset on disk, written through LeRobot's real recording API, for the policy tests.

Each episode is one straight run toward a dark wall: the wall grows as one over the distance, from a
narrow band in the middle of the view to filling it in the last frames. The first N+ frames are positive, the last N- negative
(the collision frame included), the middle unlabelled, as DESIGN.md's crash dataset has them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from lerobot.datasets.lerobot_dataset import LeRobotDataset

STATE_NAMES = [
    "x.vel", "y.vel", "z.vel", "roll.pos", "pitch.pos", "yaw.pos", "z.pos", "x.acc", "y.acc", "z.acc",
    "battery.pct",
]  # fmt: skip
ACTION_NAMES = ["x.vel", "y.vel", "z.vel", "yaw.vel"]
FPS = 10
TASK = "hallway"


def crash_features(image_shape: tuple[int, int, int], use_videos: bool) -> dict:
    """DESIGN.md's crash-dataset features."""
    return {
        "observation.images.front": {
            "dtype": "video" if use_videos else "image",
            "shape": image_shape,
            "names": ["height", "width", "channels"],
        },
        "observation.state": {"dtype": "float32", "shape": (11,), "names": STATE_NAMES},
        "action": {"dtype": "float32", "shape": (4,), "names": ACTION_NAMES},
        "crash.label": {"dtype": "int64", "shape": (1,), "names": None},
        "crash.frames_to_collision": {"dtype": "int64", "shape": (1,), "names": None},
        "next.done": {"dtype": "bool", "shape": (1,), "names": None},
    }


def approach_frame(rng: np.random.Generator, closeness: float, height: int, width: int) -> np.ndarray:
    """A light corridor with a dark wall ahead covering `closeness` (0..1) of the width, centred."""
    image = rng.uniform(0.6, 0.9) + rng.normal(0.0, 0.05, (height, width, 3))
    half = max(1, round(closeness * width / 2))
    image[:, width // 2 - half : width // 2 + half] = rng.uniform(0.1, 0.25) + rng.normal(
        0.0, 0.05, (height, 2 * half, 3)
    )
    return (np.clip(image, 0.0, 1.0) * 255).astype(np.uint8)


@dataclass(frozen=True)
class TinyCrashDataset:
    repo_id: str
    root: Path
    num_episodes: int
    frames_per_episode: int
    n_positive: int
    n_negative: int


def write_crash_dataset(
    root: Path,
    *,
    num_episodes: int = 6,
    frames_per_episode: int = 12,
    n_positive: int = 4,
    n_negative: int = 4,
    image_size: tuple[int, int] = (36, 64),
    use_videos: bool = True,
    seed: int = 0,
) -> TinyCrashDataset:
    """Write the dataset with `LeRobotDataset.create` / `add_frame` / `save_episode` / `finalize`."""
    repo_id = "local/tiny_crash"
    height, width = image_size
    dataset = LeRobotDataset.create(
        repo_id, FPS, crash_features((height, width, 3), use_videos), root=root, robot_type="ardrone"
    )
    rng = np.random.default_rng(seed)
    for _ in range(num_episodes):
        for t in range(frames_per_episode):
            to_collision = frames_per_episode - 1 - t
            label = 1 if t < n_positive else 0 if to_collision < n_negative else -1
            closeness = min(1.0, 2.5 / (to_collision + 1))  # apparent size grows as 1 / distance
            state = np.zeros(11, dtype=np.float32)
            state[[0, 6, 9, 10]] = 0.6, 1.0, 9.81, 100.0 - t
            dataset.add_frame(
                {
                    "observation.images.front": approach_frame(rng, closeness, height, width),
                    "observation.state": state,
                    "action": np.array([0.2, 0.0, 0.0, 0.0], dtype=np.float32),
                    "crash.label": np.array([label], dtype=np.int64),
                    "crash.frames_to_collision": np.array([to_collision], dtype=np.int64),
                    "next.done": np.array([to_collision == 0], dtype=bool),
                    "task": TASK,
                }
            )
        dataset.save_episode()
    dataset.finalize()
    return TinyCrashDataset(repo_id, Path(root), num_episodes, frames_per_episode, n_positive, n_negative)


@pytest.fixture(scope="session")
def crash_dataset(tmp_path_factory) -> TinyCrashDataset:
    """Six crash trajectories of twelve 36x64 frames, the front camera stored as video."""
    return write_crash_dataset(tmp_path_factory.mktemp("crash_dataset") / "tiny_crash")
