"""Writing crash trajectories as episodes of a LeRobotDataset (LeRobot's own create / add_frame /
save_episode / finalize), with their labels and what each one hit."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from lerobot.configs.video import RGBEncoderConfig
from lerobot.datasets.io_utils import to_parquet_one_row_group_per_episode
from lerobot.datasets.lerobot_dataset import LeRobotDataset

from lerobot_crash.datasets.features import (
    ACTION_KEY,
    DONE_KEY,
    EPISODE_COLUMNS,
    FRAMES_TO_COLLISION_KEY,
    IMAGE_KEY,
    LABEL_KEY,
    STATE_KEY,
    TASK,
    crash_features,
)
from lerobot_crash.datasets.labels import label_trajectory

ROBOT_TYPE = "ardrone"
# LeRobot's default codec (AV1): about 2 ms a frame at 128 x 72 here, under the simulator's ~5.5 ms
# per rendered frame; see docs/dataset.md for the measurement.
DEFAULT_VCODEC = "libsvtav1"
# Video files of at most this size (MB): LeRobot appends each episode by re-muxing the whole file,
# so smaller files keep appending cheap (a file still holds hundreds of trajectories at 128 x 72).
VIDEO_FILE_SIZE_MB = 20


@dataclass
class Trajectory:
    """One straight run up to and including its collision frame."""

    images: np.ndarray  # uint8 (L, H, W, 3)
    states: np.ndarray  # float32 (L, 11), observation.state
    actions: np.ndarray  # float32 (L, 4)
    world: str
    surface: str  # what was hit, or "unknown" when nothing says (a real flight)
    distance_m: float  # flown from the start of the run to the collision
    flight_s: float  # flight time it took: since the previous trajectory's collision (or take-off)

    def __len__(self) -> int:
        return len(self.images)


def quiet_video_logs() -> None:
    """Keep libav's per-file chatter (x264 statistics, mp4 "second pass") and datasets' progress
    bars off the terminal: a collection writes thousands of small videos."""
    import av
    import datasets

    av.logging.set_libav_level(av.logging.ERROR)
    os.environ.setdefault("SVT_LOG", "1")  # SVT-AV1's own log level: errors only
    datasets.disable_progress_bars()


class CrashDatasetWriter:
    """A new crash dataset at ``root``: ``add`` one trajectory at a time, then ``finalize``."""

    def __init__(self, root: Path, repo_id: str, fps: int, image_height: int, image_width: int,
                 labeling: dict, vcodec: str = DEFAULT_VCODEC):
        self.labeling = labeling
        self.dataset = LeRobotDataset.create(
            repo_id, fps, crash_features(image_height, image_width, labeling), root=root,
            robot_type=ROBOT_TYPE, use_videos=True, rgb_encoder=RGBEncoderConfig(vcodec=vcodec),
            video_files_size_in_mb=VIDEO_FILE_SIZE_MB,
        )
        self._episodes: list[dict] = []
        self.too_short = 0

    def add(self, trajectory: Trajectory) -> bool:
        """Label and save one trajectory as an episode; False (and counted) when it is too short."""
        labels = label_trajectory(len(trajectory), self.labeling["n_positive"], self.labeling["n_negative"])
        if labels is None:
            self.too_short += 1
            return False
        for i in range(len(trajectory)):
            self.dataset.add_frame({
                IMAGE_KEY: trajectory.images[i],
                STATE_KEY: np.asarray(trajectory.states[i], dtype=np.float32),
                ACTION_KEY: np.asarray(trajectory.actions[i], dtype=np.float32),
                LABEL_KEY: labels.label[i:i + 1],
                FRAMES_TO_COLLISION_KEY: labels.frames_to_collision[i:i + 1],
                DONE_KEY: labels.done[i:i + 1],
                "task": TASK,
            })
        self.dataset.save_episode()
        self._episodes.append({"crash/world": trajectory.world, "crash/surface": trajectory.surface,
                               "crash/distance_m": float(trajectory.distance_m),
                               "crash/flight_s": float(trajectory.flight_s)})
        return True

    @property
    def num_episodes(self) -> int:
        return len(self._episodes)

    def finalize(self) -> Path:
        self.dataset.finalize()
        write_episode_columns(self.dataset.root, self._episodes)
        return self.dataset.root


def write_episode_columns(root: Path, episodes: list[dict]) -> None:
    """Add EPISODE_COLUMNS (one dict per episode, in episode order) to ``meta/episodes``."""
    if not episodes:
        return
    for path in sorted((root / "meta" / "episodes").glob("chunk-*/file-*.parquet")):
        df = pd.read_parquet(path)
        for column in EPISODE_COLUMNS:
            df[column] = [episodes[i][column] for i in df["episode_index"]]
        to_parquet_one_row_group_per_episode(df, path)


def read_episode_columns(root: Path) -> pd.DataFrame:
    """episode_index, length and EPISODE_COLUMNS of every episode (missing columns read as unknown)."""
    frames = [pd.read_parquet(p) for p in sorted((Path(root) / "meta" / "episodes").glob("chunk-*/file-*.parquet"))]
    df = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=["episode_index", "length"])
    for column in EPISODE_COLUMNS:
        if column not in df:
            df[column] = "unknown" if column in ("crash/world", "crash/surface") else np.nan
    return df[["episode_index", "length", *EPISODE_COLUMNS]].sort_values("episode_index").reset_index(drop=True)
