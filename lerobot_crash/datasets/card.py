"""The dataset card: the README that LeRobot's ``push_to_hub`` puts on the Hub, made from what is in
the dataset itself (so it stays right after a merge of shards)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
from lerobot.datasets.io_utils import load_info
from lerobot.datasets.utils import create_lerobot_dataset_card

from lerobot_crash.datasets.features import (
    DONE_KEY,
    FRAMES_TO_COLLISION_KEY,
    IMAGE_KEY,
    LABEL_KEY,
    NEGATIVE,
    POSITIVE,
    UNLABELED,
    labeling_info,
)
from lerobot_crash.datasets.writer import read_episode_columns

PAPER = "https://arxiv.org/abs/1704.05588"
LICENSE = "apache-2.0"
TAGS = ["lerobot-crash", "ardrone", "drone", "crash", "collision-avoidance", "learning-to-fly-by-crashing"]
CITATION = """@inproceedings{gandhi2017learning,
  title={Learning to Fly by Crashing},
  author={Gandhi, Dhiraj and Pinto, Lerrel and Gupta, Abhinav},
  booktitle={IEEE/RSJ International Conference on Intelligent Robots and Systems (IROS)},
  year={2017}
}"""

_MEANING = {
    IMAGE_KEY: "front camera (16:9, AR.Drone 2.0 field of view)",
    "observation.state": "x.vel y.vel z.vel (m/s, body) roll.pos pitch.pos yaw.pos (rad) z.pos (m) "
                         "x.acc y.acc z.acc (m/s^2, body, specific force) battery.pct",
    "action": "x.vel y.vel z.vel yaw.vel: fractions in [-1, 1] of the drone's maxima (REP-103)",
    LABEL_KEY: "1 positive (first N+ frames), 0 negative (last N- frames, collision included), -1 unlabeled",
    FRAMES_TO_COLLISION_KEY: "frames left until the collision frame (0 there)",
    DONE_KEY: "true on the collision frame",
}


def _data_column(root: Path, column: str) -> pd.Series:
    files = sorted((root / "data").glob("chunk-*/file-*.parquet"))
    return pd.concat([pd.read_parquet(f, columns=[column])[column] for f in files], ignore_index=True)


def summarize(root: Path) -> dict:
    """Counts of a crash dataset on disk: crashes, frames by label, hours, worlds and what was hit."""
    root = Path(root)
    info = load_info(root)
    labeling = labeling_info(info.features)
    labels = _data_column(root, LABEL_KEY)
    episodes = read_episode_columns(root)
    provenance = {}
    for name in ("collect.json", "label.json"):
        if (root / "meta" / name).is_file():
            provenance = json.loads((root / "meta" / name).read_text())
    return {
        "crashes": int(info.total_episodes),
        "frames": int(info.total_frames),
        "fps": int(info.fps),
        "positive": int((labels == POSITIVE).sum()),
        "negative": int((labels == NEGATIVE).sum()),
        "unlabeled": int((labels == UNLABELED).sum()),
        "trajectory_h": info.total_frames / info.fps / 3600,
        "flight_h": float(episodes["crash/flight_s"].fillna(0).sum()) / 3600,
        "distance_km": float(episodes["crash/distance_m"].fillna(0).sum()) / 1000,
        "surfaces": episodes["crash/surface"].value_counts().to_dict(),
        "per_world": episodes["crash/world"].value_counts().to_dict(),
        "labeling": labeling,
        "image_shape": tuple(info.features[IMAGE_KEY]["shape"]),
        "features": {k: v for k, v in info.features.items()},
        "provenance": provenance,
    }


def _table(header: tuple[str, ...], rows: list[tuple]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def describe(summary: dict) -> str:
    """The card's description (markdown)."""
    lab = summary["labeling"]
    crashes = max(summary["crashes"], 1)
    made_by = summary["provenance"].get("made_by", "lerobot-crash")
    dropped = summary["provenance"].get("too_short_dropped")
    features = [(f"`{k}`", v["dtype"], tuple(v["shape"]), _MEANING.get(k, ""))
                for k, v in summary["features"].items() if k in _MEANING]
    surfaces = [(s, n, f"{100 * n / crashes:.1f} %") for s, n in
                sorted(summary["surfaces"].items(), key=lambda kv: (-kv[1], kv[0]))]
    worlds = [(w, n) for w, n in sorted(summary["per_world"].items())]
    counts = [
        ("crashes (episodes, one straight run each)", summary["crashes"]),
        ("frames", summary["frames"]),
        ("positive frames (label 1)", summary["positive"]),
        ("negative frames (label 0)", summary["negative"]),
        ("unlabeled frames (label -1)", summary["unlabeled"]),
        ("trajectory footage (h)", f"{summary['trajectory_h']:.2f}"),
        ("flight time, returns included (h)", f"{summary['flight_h']:.2f}"),
        ("distance flown in the runs (km)", f"{summary['distance_km']:.2f}"),
    ]
    if dropped is not None:
        counts.append(("trajectories too short to split (dropped)", dropped))
    return "\n\n".join([
        "A crash dataset in the manner of *Learning to Fly by Crashing* (Gandhi, Pinto, Gupta, IROS 2017): "
        "an AR.Drone 2.0 picks a random direction, flies straight until it hits something (detected from "
        "its accelerometer), backs off, returns to its start and goes again (the paper's Algorithm 1). "
        "Each episode is one such trajectory, from the start of the straight run to the collision frame. "
        f"Made with `{made_by}` (the lerobot-crash plugin for LeRobot).",
        "### Labels\n\n" + _table(("parameter", "value", "why"), [
            ("N+", f"{lab.get('n_positive')} frames ({lab.get('positive_s')} s)",
             "the first second of each run: every positive frame is at least N- frames before the hit"),
            ("N-", f"{lab.get('n_negative')} frames ({lab.get('negative_s')} s)",
             "the last second, about the last metre at the 1 m/s cruise: too close to brake and turn"),
            ("collision threshold", f"{lab.get('collision_threshold_m_s2')} m/s^2",
             "horizontal accelerometer; free flight reads at most ~4.2 m/s^2"),
            ("fps", summary["fps"], "one frame every 10 cm at 1 m/s"),
        ]) + "\n\nTrajectories shorter than N+ + N- frames cannot be split and are not included.",
        "### Features\n\n" + _table(("key", "dtype", "shape", "meaning"), features),
        "### Counts\n\n" + _table(("", "value"), counts),
        "### What was hit\n\n" + _table(("surface", "crashes", "share"), surfaces),
        "### Worlds\n\n" + _table(("world", "crashes"), worlds)
        + (f"\n\nWorlds flown: {', '.join(lab['worlds'])}." if lab.get("worlds") else ""),
        "### Use\n\n```python\nfrom lerobot.datasets.lerobot_dataset import LeRobotDataset\n\n"
        "ds = LeRobotDataset(REPO_ID)\nglass = LeRobotDataset(REPO_ID, episode_filter=lambda ep: "
        "ep[\"crash/surface\"] == \"glass\")\n```\n\nPer-episode columns in `meta/episodes`: `crash/world`, "
        "`crash/surface` (what was hit), `crash/distance_m`, `crash/flight_s`. Train the classifier with "
        "`lerobot-train --policy.type=crash_classifier --dataset.repo_id=REPO_ID`.",
    ])


def card_tags(summary: dict) -> list[str]:
    simulated = summary["provenance"].get("made_by") == "lerobot-crash collect"
    return TAGS + (["simulation"] if simulated else [])


def card_kwargs(summary: dict, repo_id: str) -> dict:
    """What LeRobot's ``create_lerobot_dataset_card`` / ``push_to_hub(**card_kwargs)`` fill in
    (the license goes separately: push_to_hub takes it as its own argument)."""
    return {"dataset_description": describe(summary).replace("REPO_ID", f'"{repo_id}"'),
            "paper": PAPER, "citation_bibtex": CITATION}


def write_card(root: Path, repo_id: str) -> Path:
    """README.md in the dataset root: the card exactly as push_to_hub would make it."""
    root = Path(root)
    summary = summarize(root)
    card = create_lerobot_dataset_card(tags=card_tags(summary), dataset_info=load_info(root),
                                       repo_id=repo_id, license=LICENSE, **card_kwargs(summary, repo_id))
    card.save(root / "README.md")
    return root / "README.md"
