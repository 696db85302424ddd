"""`--env.type=crash_indoor`: the paper's evaluation flights for `lerobot-eval` (LeRobot `EnvConfig`).

Importing this module is cheap: the gym env (MuJoCo) is imported when the envs are created.
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from functools import partial

import gymnasium as gym
from lerobot.configs import FeatureType, PolicyFeature
from lerobot.envs.configs import EnvConfig, _make_vec_env_cls
from lerobot.envs.utils import freeze_after_episode_end
from lerobot.utils.constants import ACTION, OBS_ENV_STATE, OBS_IMAGES, OBS_STATE

# The module that registers the gym id when imported (`EnvConfig.create_envs` imports it if needed).
ENV_MODULE = "lerobot_crash.envs.crash_indoor"
# One id for every building: the world travels in gym_kwargs, so a floor-plan path works too.
GYM_ID = "lerobot_crash/CrashIndoor-v0"


@EnvConfig.register_subclass("crash_indoor")
@dataclass
class CrashIndoorEnvConfig(EnvConfig):
    """A simulated AR.Drone flying one building from its five start poses (seeds % 5).

    `lerobot-eval --env.type=crash_indoor --env.task=hallway --eval.n_episodes=5 --eval.batch_size=5`
    flies the paper's five runs: lerobot-eval seeds them 1000-1004, start poses 0-4;
    `avg_sum_reward` is the average distance (m). See `CrashIndoorEnv` for spaces and ending.
    """

    # A world name (`lerobot-crash worlds` lists them) or the path of a floor-plan file (.yaml).
    task: str | None = "hallway"
    # Control rate (Hz): a new command every 100 ms, what the learned policy's three crops through
    # its backbone take on a laptop CPU and what the AR.Drone's video stream sustains over WiFi; a
    # 5-minute flight is 3000 frames.
    fps: int = 10
    # Seconds of flight on one battery: the AR.Drone's 5 minutes (the paper's maximum flight time).
    battery_s: float = 300.0
    # Front-camera size (px, 16:9): small for CPU rendering; 640 x 360 is the real drone's.
    observation_width: int = 128
    observation_height: int = 72
    # The small-loop rule ("spinning on spot"): a 360 deg turn within 20 s without leaving a 1 m
    # disc. 20 s fits a full turn at 18 deg/s, slower than any controller here turns in place.
    loop_window_s: float = 20.0
    loop_radius_m: float = 1.0
    loop_turn_deg: float = 360.0
    # Where finished flights are written as JSON (start pose, true path, end); None writes nothing.
    trajectory_dir: str | None = None
    # `render()` returns the front camera, for lerobot-eval's videos.
    render_mode: str = "rgb_array"
    # Render the front camera; false leaves the pixels black, for policies that never look (the
    # privileged baselines), whose flights it does not change, at a fraction of the cost.
    camera: bool = True
    features: dict[str, PolicyFeature] = field(default_factory=dict)
    features_map: dict[str, str] = field(
        default_factory=lambda: {
            ACTION: ACTION,
            "agent_pos": OBS_STATE,
            "environment_state": OBS_ENV_STATE,
            "pixels/front": f"{OBS_IMAGES}.front",
        }
    )

    def __post_init__(self):
        if not self.task:
            raise ValueError("--env.task must name a world (see `lerobot-crash worlds`) or a floor-plan file")
        if self.fps <= 0:
            raise ValueError(f"--env.fps must be a positive control rate in Hz, got {self.fps}")
        if self.battery_s <= 0:
            raise ValueError(f"--env.battery_s must be positive (seconds of flight), got {self.battery_s}")
        self.features = {
            ACTION: PolicyFeature(type=FeatureType.ACTION, shape=(4,)),
            "agent_pos": PolicyFeature(type=FeatureType.STATE, shape=(11,)),
            "environment_state": PolicyFeature(type=FeatureType.ENV, shape=(4,)),
            "pixels/front": PolicyFeature(
                type=FeatureType.VISUAL, shape=(self.observation_height, self.observation_width, 3)
            ),
        }

    @property
    def package_name(self) -> str:
        return ENV_MODULE

    @property
    def gym_id(self) -> str:
        return GYM_ID

    @property
    def episode_length(self) -> int:
        """Control steps in one battery."""
        return math.ceil(round(self.battery_s * self.fps, 6))

    @property
    def gym_kwargs(self) -> dict:
        return {
            "world": self.task,
            "fps": self.fps,
            "battery_s": self.battery_s,
            "observation_width": self.observation_width,
            "observation_height": self.observation_height,
            "loop_window_s": self.loop_window_s,
            "loop_radius_m": self.loop_radius_m,
            "loop_turn_deg": self.loop_turn_deg,
            "trajectory_dir": self.trajectory_dir,
            "render_mode": self.render_mode,
            "camera": self.camera,
            "max_episode_steps": self.episode_length,
        }

    def create_envs(self, n_envs: int, use_async_envs: bool = False) -> dict[str, dict[int, gym.vector.VectorEnv]]:
        """As `EnvConfig.create_envs`, with LeRobot's `FreezeAfterEpisodeEnd` around each drone: a run
        that ended stops flying (no rendering, no autoreset into a discarded flight) while the
        others in the batch go on, and its trajectory file is written once."""
        if self.gym_id not in gym.registry:
            importlib.import_module(self.package_name)
        # "module:id" makes gym import the module first, also in an async env's fresh worker process.
        make_one = freeze_after_episode_end(partial(
            gym.make, f"{self.package_name}:{self.gym_id}", disable_env_checker=self.disable_env_checker,
            **self.gym_kwargs,
        ))
        env_cls = _make_vec_env_cls(use_async_envs, n_envs)
        extra = {"context": "forkserver"} if env_cls is gym.vector.AsyncVectorEnv else {}
        vec = env_cls([make_one] * n_envs, autoreset_mode=gym.vector.AutoresetMode.NEXT_STEP, **extra)
        return {self.type: {0: vec}}
