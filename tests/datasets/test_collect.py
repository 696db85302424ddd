"""`lerobot-crash collect`: Algorithm 1 in the simulator written directly as the crash dataset, a
real LeRobotDataset v3 that LeRobot reads back; interrupted runs continue where they stopped, and
shards merge with LeRobot's own aggregation."""

from __future__ import annotations

import json
import os
import multiprocessing as mp
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import torch
from lerobot.datasets.aggregate import aggregate_datasets
from lerobot.datasets.lerobot_dataset import LeRobotDataset

from lerobot_crash.datasets.collect import CollectConfig, CollectError, collect, main
from lerobot_crash.datasets.features import (
    DONE_KEY,
    FRAMES_TO_COLLISION_KEY,
    IMAGE_KEY,
    LABEL_KEY,
    TASK,
    crash_features,
)
from lerobot_crash.datasets.labels import label_trajectory
from lerobot_crash.datasets.writer import read_episode_columns
from lerobot_crash.envs.sim import ACTION_NAMES, STATE_NAMES

CRASHES = 6  # as many as the `collected` fixture (conftest.py) has
REPO = "local/test_crashes"


def settings(worlds, out, **overrides) -> CollectConfig:
    return CollectConfig(**{"out": out, "crashes": CRASHES, "worlds": ",".join(worlds), "repo_id": REPO,
                            "image_width": 32, "image_height": 18, **overrides})


def test_the_dataset_reads_back_through_lerobot_with_the_schema(collected):
    out, summary = collected
    ds = LeRobotDataset(REPO, root=out)
    assert ds.num_episodes == summary["crashes"] == CRASHES
    expected = crash_features(18, 32)
    for key, feature in expected.items():
        assert ds.features[key]["dtype"] == feature["dtype"] and tuple(ds.features[key]["shape"]) == feature["shape"]
    assert ds.features["observation.state"]["names"] == list(STATE_NAMES)
    assert ds.features["action"]["names"] == list(ACTION_NAMES)
    item = ds[len(ds) - 1]
    assert item[IMAGE_KEY].shape == (3, 18, 32) and item[IMAGE_KEY].dtype.is_floating_point
    assert item["observation.state"].shape == (11,) and item["action"].shape == (4,)
    assert str(item[LABEL_KEY].dtype) == "torch.int64" and str(item[DONE_KEY].dtype) == "torch.bool"
    assert item[LABEL_KEY].item() == 0 and item[DONE_KEY].item() and item[FRAMES_TO_COLLISION_KEY].item() == 0
    assert item["task"] == TASK
    views = torch.stack([ds[i][IMAGE_KEY] for i in range(0, len(ds), 5)])
    assert views.std() > 0.05, "the frames are blank"


def test_labels_follow_n_plus_and_n_minus_in_every_episode(collected):
    out, _ = collected
    ds = LeRobotDataset(REPO, root=out)
    info = ds.meta.features[LABEL_KEY]["info"]
    assert (info["n_positive"], info["n_negative"], info["collision_threshold_m_s2"]) == (10, 10, 10.0)
    assert len(info["worlds"]) == 2
    frames = ds.hf_dataset.to_pandas()
    for ep, episode in frames.groupby("episode_index"):
        expected = label_trajectory(len(episode), 10, 10)
        assert expected is not None, "a trajectory too short to split was kept"
        assert episode[LABEL_KEY].tolist() == expected.label.tolist()
        assert episode[FRAMES_TO_COLLISION_KEY].tolist() == expected.frames_to_collision.tolist()
        assert episode[DONE_KEY].tolist() == expected.done.tolist()
        last_state = episode["observation.state"].iloc[-1]
        assert np.hypot(last_state[7], last_state[8]) >= 10.0, "the last frame is the hit"


def test_every_episode_says_where_it_flew_and_what_it_hit(collected, worlds):
    out, summary = collected
    episodes = read_episode_columns(out)
    assert sorted(episodes["crash/world"].unique()) == sorted(Path(w).stem for w in worlds)
    assert set(episodes["crash/surface"]) <= {"wall", "glass", "chair", "frame"}
    assert (episodes["crash/distance_m"] > 0.5).all() and (episodes["crash/flight_s"] > 0).all()
    assert summary["positive"] == summary["negative"] == 10 * CRASHES
    glass = LeRobotDataset(REPO, root=out, episode_filter=lambda ep: ep["crash/surface"] == "wall")
    assert glass.num_episodes == (episodes["crash/surface"] == "wall").sum()


def test_nothing_of_the_work_in_progress_is_left_in_the_dataset(collected):
    out, _ = collected
    assert sorted(p.name for p in out.iterdir()) == ["README.md", "data", "meta", "videos"]
    assert not list(out.rglob("*.npz")) and not (out / "images").exists()
    assert json.loads((out / "meta" / "collect.json").read_text())["settings"]["crashes"] == CRASHES


def _kept(out: Path) -> int:
    """Trajectories safely on disk in an unfinished collection."""
    work = out / ".collect"
    staged = len(list(work.glob("*/staged/traj-*[0-9].npz")))
    segments = sum(json.loads(p.read_text())["count"] for p in work.glob("*/segment-*[0-9]/segment.json"))
    return staged + segments


def _when(condition, then, timeout_s=300):
    """Do ``then`` from a helper thread as soon as ``condition`` holds (or give up)."""

    def watch():
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if condition():
                then()
                return
            time.sleep(0.05)

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    return thread


def test_interrupted_runs_continue_to_the_same_number_of_crashes(worlds, tmp_path, capsys):
    # Enough crashes that each interruption lands while the workers are still flying.
    cfg = settings(worlds, tmp_path / "crashes", workers=2, placement="start_poses", crashes=120)
    args = [f"--{k}={v}" for k, v in (("out", cfg.out), ("crashes", cfg.crashes), ("worlds", cfg.worlds),
                                       ("repo_id", REPO), ("image_width", 32), ("image_height", 18), ("workers", 2),
                                       ("placement", "start_poses"))]

    # Ctrl-C once the first crash is on disk: a real SIGINT, as a terminal sends it, which also wakes a
    # main thread blocked waiting for the workers' reports.
    _when(lambda: (cfg.out / ".collect").exists() and _kept(cfg.out) >= 1,
          lambda: os.kill(os.getpid(), signal.SIGINT))
    assert main(args) == 130
    assert "interrupted" in capsys.readouterr().err and not mp.active_children()
    after_interrupt = _kept(cfg.out)
    assert 1 <= after_interrupt < cfg.crashes

    # A worker killed outright (out of memory, kill -9) once it has added a crash: the run stops and says so.
    def kill_a_worker():
        os.kill(mp.active_children()[0].pid, signal.SIGKILL)

    _when(lambda: _kept(cfg.out) > after_interrupt and mp.active_children(), kill_a_worker)
    assert main(args) == 1
    assert "a worker stopped" in capsys.readouterr().err
    assert _kept(cfg.out) > after_interrupt

    # The same command again finishes the job: as many crashes as an uninterrupted run.
    assert main(args) == 0
    assert LeRobotDataset(REPO, root=cfg.out).num_episodes == cfg.crashes


def test_shards_collected_apart_merge_with_lerobot_into_the_whole(worlds, tmp_path):
    parts = []
    for shard in ("0/2", "1/2"):
        out = tmp_path / shard.replace("/", "-of-")
        parts.append((out, collect(settings(worlds, out, workers=1, shard=shard), progress=False)))
    per_world = [set(read_episode_columns(out)["crash/world"]) for out, _ in parts]
    assert len(per_world[0]) == len(per_world[1]) == 1 and per_world[0] != per_world[1]
    aggregate_datasets([REPO, REPO], REPO, roots=[out for out, _ in parts], aggr_root=tmp_path / "merged")
    merged = LeRobotDataset(REPO, root=tmp_path / "merged")
    assert merged.num_episodes == sum(s["crashes"] for _, s in parts) == CRASHES
    assert set(read_episode_columns(tmp_path / "merged")["crash/world"]) == per_world[0] | per_world[1]


def test_a_dataset_directory_that_is_in_use_is_refused(worlds, tmp_path, collected):
    with pytest.raises(CollectError, match="already holds a finished dataset"):
        collect(settings(worlds, collected[0]), progress=False)
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "notes.txt").write_text("mine")
    with pytest.raises(CollectError, match="not empty"):
        collect(settings(worlds, tmp_path / "busy"), progress=False)
    assert (tmp_path / "busy" / "notes.txt").read_text() == "mine"


def test_continuing_with_other_settings_is_refused(worlds, tmp_path):
    out = tmp_path / "crashes"
    (out / ".collect").mkdir(parents=True)
    (out / ".collect" / "config.json").write_text(json.dumps(
        {**json.loads(json.dumps(CollectConfig(out=out).__dict__, default=str)), "fps": 30}))
    with pytest.raises(CollectError, match="other settings.*fps"):
        collect(settings(worlds, out), progress=False)


@pytest.mark.parametrize("bad, message", [
    ({"crashes": 0}, "--crashes must be at least 1"),
    ({"shard": "2/2"}, "need 0 <= I < N"),
    ({"shard": "half"}, "must look like I/N"),
    ({"localizer": "gps"}, "--localizer must be one of"),
    ({"placement": "anywhere"}, "--placement must be one of random, start_poses"),
    ({"placement_clearance_m": 0.2}, "at least the hull's half-diagonal, 0.35 m"),
])
def test_bad_settings_say_what_is_wrong(bad, message):
    with pytest.raises(ValueError, match=message):
        CollectConfig(out=Path("unused"), **bad)


def test_an_unknown_world_is_named(tmp_path):
    with pytest.raises(ValueError, match="unknown world 'atlantis'"):
        collect(CollectConfig(out=tmp_path / "x", worlds="atlantis"), progress=False)
    assert not (tmp_path / "x").exists()
