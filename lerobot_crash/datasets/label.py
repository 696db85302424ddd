"""``lerobot-crash label``: raw flights (one LeRobot episode per flight, as ``lerobot-crash record``
or ``lerobot-record --robot.type=ardrone`` write them) into the crash dataset.

Each flight is cut at every collision the accelerometer shows; the straight run that led to it is
kept, return-to-start and turning segments are dropped, and each kept trajectory is labelled (N+
positive, N- negative, the middle unlabeled). The raw dataset is only read.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass, field
from pathlib import Path

import draccus
import httpx
import numpy as np
from lerobot.datasets.lerobot_dataset import LeRobotDataset
from lerobot.datasets.video_utils import decode_video_frames

from lerobot_crash.datasets.card import summarize, write_card
from lerobot_crash.datasets.features import ACTION_KEY, IMAGE_KEY, STATE_INDEX, STATE_KEY
from lerobot_crash.datasets.labels import LabelingConfig, label_trajectory, segment_flight
from lerobot_crash.datasets.writer import DEFAULT_VCODEC, CrashDatasetWriter, Trajectory, quiet_video_logs
from lerobot_crash.envs.sim import ACTION_NAMES, STATE_NAMES


@dataclass
class LabelConfig:
    # The raw flights: a local LeRobotDataset root ...
    root: Path | None = None
    # ... or (without --root) a Hub dataset repo id, downloaded first.
    repo_id: str | None = None
    # The crash dataset to create (a new directory).
    out: Path | None = None
    # Its name in meta/info.json (the Hub repo id is chosen at push time).
    out_repo_id: str = "local/crash_labeled"
    # Where the flights were flown, for the card (the recording cannot tell).
    world: str = "unknown"
    # Video codec of the new dataset (LeRobot's default: AV1).
    vcodec: str = DEFAULT_VCODEC
    labeling: LabelingConfig = field(default_factory=LabelingConfig)


class LabelError(RuntimeError):
    """The raw dataset cannot be labelled; the message says why and what to do."""


def _check_raw(raw: LeRobotDataset) -> None:
    features = raw.meta.features
    for key, names in ((STATE_KEY, STATE_NAMES), (ACTION_KEY, ACTION_NAMES)):
        if key not in features or list(features[key].get("names") or []) != list(names):
            found = features.get(key, {}).get("names")
            raise LabelError(f"the raw dataset's {key!r} must have the AR.Drone's names {list(names)} "
                             f"(record it with --robot.type=ardrone); it has {found}")
    if IMAGE_KEY not in features:
        cameras = [k for k, v in features.items() if v["dtype"] in ("video", "image")]
        raise LabelError(f"the raw dataset has no {IMAGE_KEY!r} camera (it has {cameras or 'none'})")


def _frames(raw: LeRobotDataset, episode: int, first: int, count: int, rows: np.ndarray) -> np.ndarray:
    """Frames first .. first+count-1 of an episode as uint8 (count, H, W, 3)."""
    if raw.meta.features[IMAGE_KEY]["dtype"] == "video":
        start = raw.meta.episodes[episode][f"videos/{IMAGE_KEY}/from_timestamp"]
        timestamps = [start + (first + i) / raw.fps for i in range(count)]
        path = raw.root / raw.meta.get_video_file_path(episode, IMAGE_KEY)
        frames = decode_video_frames(path, timestamps, raw.tolerance_s, return_uint8=True)
    else:
        frames = np.stack([raw[int(i)][IMAGE_KEY].numpy() * 255 for i in rows[first:first + count]])
    return np.ascontiguousarray(np.asarray(frames).round().clip(0, 255).astype(np.uint8).transpose(0, 2, 3, 1))


def label(cfg: LabelConfig) -> dict:
    """Write the crash dataset of ``cfg.root`` (or ``cfg.repo_id``) to ``cfg.out``; its summary."""
    if cfg.out is None:
        raise LabelError("--out is required: the directory of the new crash dataset")
    if cfg.root is None and cfg.repo_id is None:
        raise LabelError("give the raw flights with --root DIR (or --repo_id USER/NAME on the Hub)")
    out = Path(cfg.out).resolve()
    if cfg.root is not None:
        root = Path(cfg.root).resolve()
        if not (root / "meta" / "info.json").is_file():
            raise LabelError(f"{root} is not a LeRobot dataset (no meta/info.json)")
        if out == root or root in out.parents:
            raise LabelError(f"--out {out} is inside the raw dataset {root}: the raw flights are never modified")
    if out.exists():
        raise LabelError(f"{out} already exists: choose a new directory for --out")
    quiet_video_logs()
    try:
        raw = LeRobotDataset(cfg.repo_id or "local/raw_flights", root=cfg.root)
    except (OSError, httpx.HTTPError) as exc:  # offline, unreachable, not found, not allowed
        raise LabelError(f"cannot read the raw flights {cfg.repo_id or cfg.root}: {type(exc).__name__}: {exc}") from None
    _check_raw(raw)
    fps = raw.fps
    labeling = cfg.labeling.info(fps, [cfg.world])
    n_pos, n_neg = labeling["n_positive"], labeling["n_negative"]
    height, width = raw.meta.features[IMAGE_KEY]["shape"][:2]
    table = raw.hf_dataset.select_columns(["episode_index", "index", STATE_KEY, ACTION_KEY]).to_pandas()
    writer = None
    collisions = too_short = 0
    for episode, flight in table.groupby("episode_index", sort=True):
        states = np.stack(flight[STATE_KEY].to_numpy()).astype(np.float32)
        actions = np.stack(flight[ACTION_KEY].to_numpy()).astype(np.float32)
        previous_end = 0
        for first, hit in segment_flight(states, actions, cfg.labeling.collision_threshold):
            collisions += 1
            length = hit - first + 1
            if label_trajectory(length, n_pos, n_neg) is None:
                too_short += 1
                continue
            if writer is None:
                writer = CrashDatasetWriter(out, cfg.out_repo_id, fps, height, width, labeling, cfg.vcodec)
            forward = states[first:hit, STATE_INDEX["x.vel"]]
            writer.add(Trajectory(
                images=_frames(raw, int(episode), first, length, flight["index"].to_numpy()),
                states=states[first:hit + 1], actions=actions[first:hit + 1], world=cfg.world, surface="unknown",
                distance_m=float(np.sum(forward) / fps), flight_s=(hit - previous_end) / fps))
            previous_end = hit
    if writer is None:
        raise LabelError(f"no trajectory to keep: {collisions} collisions found in {raw.num_episodes} flights, "
                         f"{too_short} of them too short to split (N+ + N- = {n_pos + n_neg} frames)")
    writer.finalize()
    (out / "meta" / "label.json").write_text(json.dumps({
        "made_by": "lerobot-crash label", "source": cfg.repo_id or str(cfg.root), "flights": raw.num_episodes,
        "collisions": collisions, "too_short_dropped": too_short}, indent=2))
    write_card(out, cfg.out_repo_id)
    summary = summarize(out)
    summary.update(collisions=collisions, too_short_dropped=too_short, flights=raw.num_episodes)
    return summary


def main(argv: list[str] | None = None) -> int:
    try:
        cfg = draccus.parse(LabelConfig, args=sys.argv[1:] if argv is None else argv)
        summary = label(cfg)
    except (LabelError, ValueError) as exc:
        print(f"lerobot-crash label: {exc}", file=sys.stderr)
        return 1
    print(f"{cfg.out}: {summary['crashes']} crashes from {summary['flights']} flights "
          f"({summary['collisions']} collisions, {summary['too_short_dropped']} too short to split dropped); "
          f"{summary['frames']} frames: {summary['positive']} positive, {summary['negative']} negative, "
          f"{summary['unlabeled']} unlabeled")
    return 0
