"""depth_prediction: a monocular depth network trained on glass-blind depth labels, flown toward the
deepest part of its depth map."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
from baseline_flights import fly, write_plan

from lerobot.datasets.lerobot_dataset import LeRobotDataset
from lerobot.policies.factory import make_policy
from lerobot.datasets.dataset_metadata import LeRobotDatasetMetadata

from lerobot_crash.envs.crash_indoor import CrashIndoorEnv
from lerobot_crash.envs.sim import SimConfig, Simulator, StartPose, load_world
from lerobot_crash.envs.sim.floorplan import FloorPlan, Glass, Wall, dumps
from lerobot_crash.policies.depth_prediction import DepthPredictionConfig, DepthPredictionPolicy
from lerobot_crash.policies.depth_prediction.configuration_depth_prediction import DEPTH_KEY
from lerobot_crash.policies.depth_prediction.depth_dataset import (
    IMAGE_KEY,
    free_places,
    half_resolution_nearest,
    record_depth_dataset,
    sensor_depth,
)
from lerobot_crash.policies.depth_prediction.modeling_depth_prediction import DeepestDirectionController

BIN = Path(sys.executable).parent


def glass_corridor(folder: Path) -> str:
    """A 2 m wide, 14 m long corridor closed by a glass pane at x = 6."""
    plan = FloorPlan(name="glass_corridor", walls=(Wall(((0, -1), (14, -1), (14, 1), (0, 1)), closed=True),),
                     glass=(Glass(((6, -1), (6, 1))),), start_poses=(StartPose((2.0, 0.0), 0.0),) * 5)
    path = Path(folder) / "glass_corridor.yaml"
    path.write_text(dumps(plan))
    return str(path)


def dead_end(folder: Path) -> str:
    """An 8 m x 8 m hall: the drone starts facing its east wall 6 m away."""
    return write_plan(folder, "hall", [((-4, -4), (4, -4), (4, 4), (-4, 4))], [(-2.0, 0.0, 0.0)] * 5)


@pytest.fixture(scope="module")
def depth_dataset(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("depth")
    root = folder / "crash_depth"
    record_depth_dataset(root, frames=24, worlds=["train_00", "train_01", glass_corridor(folder)], progress=lambda _: None)
    return root


def depth_map(near_columns: slice | None = None, far_columns: slice | None = None, near=0.8, far=9.0,
              base=3.0, shape=(36, 64)) -> torch.Tensor:
    depth = torch.full((1, 1, *shape), base)
    if near_columns is not None:
        depth[..., near_columns] = near
    if far_columns is not None:
        depth[..., far_columns] = far
    return depth


def test_the_controller_flies_toward_the_deepest_direction():
    controller = DeepestDirectionController(DepthPredictionConfig(device="cpu"))
    left = controller(depth_map(far_columns=slice(0, 12)))[0]
    assert left[0] == pytest.approx(0.2) and left[3] > 0.1  # forward, turning left (REP-103)
    controller.reset()
    right = controller(depth_map(far_columns=slice(52, 64)))[0]
    assert right[0] == pytest.approx(0.2) and right[3] < -0.1


def test_the_controller_stops_and_turns_when_the_centre_gets_close():
    controller = DeepestDirectionController(DepthPredictionConfig(device="cpu"))
    blocked = depth_map(near_columns=slice(20, 44), far_columns=slice(0, 10))
    action = controller(blocked)[0]
    assert action[0] == 0.0 and action[3] == pytest.approx(0.3)  # in place, toward the deeper left
    # It keeps turning that way until ahead is clear beyond clear_depth_m, not merely stop_depth_m.
    almost_clear = depth_map(near_columns=slice(20, 44), near=1.5, far_columns=slice(52, 64))
    assert controller(almost_clear)[0][3] == pytest.approx(0.3)
    clear = depth_map(base=4.0)
    assert controller(clear)[0][0] == pytest.approx(0.2)


def test_flying_on_a_depth_sensor_it_turns_at_walls_but_flies_into_glass(tmp_path):
    """The controller on the simulator's own depth (a perfect sensor-trained network): it avoids an
    opaque wall, and meets the paper's failure, a glass pane it sees through."""
    controller = DeepestDirectionController(DepthPredictionConfig(device="cpu"))
    env = CrashIndoorEnv(dead_end(tmp_path), battery_s=25.0)
    env.reset(seed=0)
    while True:
        action = controller(torch.from_numpy(sensor_depth(env.sim))[None, None])[0].numpy()
        _, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    assert truncated and not info["collided"]  # 25 s in an 8 m hall without touching a wall
    assert info["distance_m"] > 5.0
    controller.reset()
    env = CrashIndoorEnv(glass_corridor(tmp_path), battery_s=25.0)
    env.reset(seed=0)
    while True:
        action = controller(torch.from_numpy(sensor_depth(env.sim))[None, None])[0].numpy()
        _, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    assert info["collided"] and info["collision_surface"] == "glass"


def test_the_dataset_labels_are_the_simulators_glass_blind_depth(depth_dataset, tmp_path):
    dataset = LeRobotDataset("local/crash_depth", root=depth_dataset)
    assert dataset.meta.total_episodes == 3 and dataset.meta.total_frames == 24
    assert dataset.meta.features[DEPTH_KEY]["info"]["is_depth_map"]
    assert dataset.meta.depth_keys == [DEPTH_KEY]
    # The glass world's first frame, rebuilt from the same place: depth (mm on read) matches.
    plan = load_world(str(depth_dataset.parent / "glass_corridor.yaml"))
    first = [i for i in range(len(dataset)) if dataset[i]["episode_index"] == 2][0]
    frame = dataset[first]
    assert tuple(frame[IMAGE_KEY].shape) == (3, 72, 128) and tuple(frame[DEPTH_KEY].shape) == (1, 36, 64)
    sim = Simulator(plan, SimConfig())
    # The generator draws each world's places in turn from one generator: replay the first two worlds' draws.
    rng = np.random.default_rng(0)
    free_places(load_world("train_00"), rng, 8)
    free_places(load_world("train_01"), rng, 8)
    place = free_places(plan, rng, 8)[0]
    sim.reset(place)
    expected = half_resolution_nearest(sensor_depth(sim))[..., 0]
    np.testing.assert_allclose(frame[DEPTH_KEY][0].numpy() / 1000.0, expected, rtol=1e-3)
    # Behind glass: from the corridor's start, the label in the middle is the far wall, not the pane,
    # while the camera still shows the pane's frame and the drone still hits the pane.
    sim.reset(StartPose((2.0, 0.0), 0.0))
    centre = half_resolution_nearest(sensor_depth(sim))[18, 32, 0]
    assert centre > 10.0  # the end wall at x = 14, not the pane at x = 6
    assert sim.model.geom_rgba[[i for i in range(sim.model.ngeom) if sim.model.geom(i).name.startswith("glass:")], 3].min() > 0
    sim.close()


@pytest.fixture
def one_thread():
    """One torch thread: on a small, busy machine two threads spin against each other."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def test_the_network_learns_depth(depth_dataset, one_thread):
    torch.manual_seed(0)
    dataset = LeRobotDataset("local/crash_depth", root=depth_dataset)
    meta = LeRobotDatasetMetadata("local/crash_depth", root=depth_dataset)
    policy = make_policy(DepthPredictionConfig(device="cpu", push_to_hub=False, channels=(8, 16, 24, 32)), ds_meta=meta)
    assert policy.config.image_key == IMAGE_KEY
    batch = {k: torch.stack([dataset[i][k] for i in range(0, len(dataset), 2)]) for k in (IMAGE_KEY, DEPTH_KEY)}
    optimizer = torch.optim.Adam(policy.parameters(), lr=3e-3)
    policy.train()
    first = policy.forward(batch)[0].item()
    for _ in range(80):
        loss, _ = policy.forward(batch)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    policy.eval()
    assert policy.forward(batch)[0].item() < 0.5 * first


def test_lerobot_train_trains_it_and_the_checkpoint_flies(depth_dataset, tmp_path):
    out = tmp_path / "train"
    done = subprocess.run(
        [str(BIN / "lerobot-train"), "--policy.type=depth_prediction", "--policy.device=cpu",
         "--policy.push_to_hub=false", "--dataset.repo_id=local/crash_depth", f"--dataset.root={depth_dataset}",
         "--steps=4", "--batch_size=4", "--num_workers=0", "--save_freq=4", "--log_freq=2",
         f"--output_dir={out}"],
        capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    checkpoint = out / "checkpoints" / "last" / "pretrained_model"
    policy = DepthPredictionPolicy.from_pretrained(checkpoint)
    assert policy.config.depth_key == DEPTH_KEY and policy.config.image_key == IMAGE_KEY
    info, [record] = fly(policy, dead_end(tmp_path), tmp_path, battery_s=3.0)
    assert record["end_reason"] in ("battery", "collision", "small_loop")
    assert info["per_episode"][0]["sum_reward"] == pytest.approx(record["distance_m"], rel=1e-4)


def test_bad_settings_say_what_is_wrong():
    with pytest.raises(ValueError, match="depth_unit"):
        DepthPredictionConfig(device="cpu", depth_unit="inch")
    with pytest.raises(ValueError, match="stop_depth_m < clear_depth_m"):
        DepthPredictionConfig(device="cpu", stop_depth_m=3.0, clear_depth_m=2.0)
    with pytest.raises(FileExistsError, match="exists"):
        record_depth_dataset(Path(__file__).parent, frames=2, worlds=["train_00"])
