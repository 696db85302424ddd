"""The paper's evaluation flight (section IV) as a gymnasium env: fly a simulated AR.Drone through a
building until it crashes, spins on the spot, or its battery runs out.

Importing this module registers the gym id :data:`GYM_ID` (LeRobot's `EnvConfig.create_envs` imports
it when the id is not registered yet).
"""

from __future__ import annotations

import json
import math
from collections import deque
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from lerobot_crash.envs.sim import ACTION_NAMES, STATE_NAMES, DroneParams, SimConfig, Simulator, load_world

GYM_ID = "lerobot_crash/CrashIndoor-v0"  # the same as CrashIndoorEnvConfig.gym_id
# The true pose in `observation["environment_state"]`: world frame, metres and radians.
ENVIRONMENT_STATE_NAMES = ("x.pos", "y.pos", "z.pos", "yaw.pos")
# Why an episode ended, in `info["end_reason"]` ("" while it runs).
END_COLLISION, END_SMALL_LOOP, END_BATTERY = "collision", "small_loop", "battery"


class CrashIndoorEnv(gym.Env):
    """
    ## Description

    The evaluation of "Learning to Fly by Crashing" (Gandhi, Pinto, Gupta, IROS 2017): the drone
    starts hovering at one of the building's five start poses and flies the policy's velocity
    commands; the score is how far and how long it flies before the run ends. The building is a
    floor plan (`world`: one of the six test worlds, a training world, or a floor-plan file), the
    drone the simulated AR.Drone 2.0 of `lerobot_crash.envs.sim` (MuJoCo, 200 Hz physics).

    ## Action Space

    A `Box(-1, 1, (4,), float32)`: DESIGN.md's action, each a fraction of the drone's maximum, in
    the body frame (REP-103), held for one control period of `1 / fps` seconds.

    | Num | Action    | At 1                      |
    |-----|-----------|---------------------------|
    | 0   | `x.vel`   | forward, 3 m/s            |
    | 1   | `y.vel`   | left, 3 m/s               |
    | 2   | `z.vel`   | up, 0.7 m/s               |
    | 3   | `yaw.vel` | turn left, 100 deg/s      |

    ## Observation Space

    A `Dict`:
    - `pixels`: `{"front": Box(0, 255, (observation_height, observation_width, 3), uint8)}`, the
      front camera (16:9, 92 deg diagonal field of view); LeRobot names it `observation.images.front`.
    - `agent_pos`: `Box(-inf, inf, (11,), float32)`, what the drone itself reports, in DESIGN.md's
      `observation.state` order: `x.vel y.vel z.vel` (m/s, body, from its drifting odometry),
      `roll.pos pitch.pos yaw.pos` (rad; yaw is the drone's drifting estimate), `z.pos` (m),
      `x.acc y.acc z.acc` (m/s^2, body, the peak of the step), `battery.pct`.
    - `environment_state`: `Box(-inf, inf, (4,), float32)`, the TRUE pose `x.pos y.pos z.pos yaw.pos`
      in the building's frame (m, rad). A real drone has no such sensor: only the privileged
      baselines (map oracle, best straight line) read it; LeRobot names it `observation.environment_state`.

    ## Rewards

    The metres flown during the step (the drone's path length), so the sum of rewards is the
    distance flown, the paper's "average distance" when averaged over runs.

    ## Starting State

    `reset(seed=s)` starts from start pose `s % 5` of the building (seeds 0-4, or lerobot-eval's
    1000-1004, are the paper's five runs), airborne at the flying height, with the sensor noise
    seeded by `s`. `options={"pose": k}` picks the pose explicitly.

    ## Episode End

    1. Termination, collision: the simulator reports a contact of the hull with anything (wall,
       glass, furniture, floor, ceiling); `info["collided"]` and `info["collision_surface"]`.
    2. Termination, small loop (the paper ends runs "when they take small loops (spinning on
       spot)"): within the last `loop_window_s` seconds the drone turned through `loop_turn_deg`
       (summing the absolute change of its true heading from step to step) while never being more
       than `loop_radius_m` from where it is now. Hovering without turning is not a loop.
    3. Truncation, battery: `battery_s` seconds of flight (the AR.Drone's 5 minutes);
       `info["is_success"]` is then true: the drone flew its whole battery.

    ## Info

    `distance_m` (total so far), `flight_time_s`, `collided`, `collision_surface` ("" if none),
    `is_success`, `end_reason` ("collision", "small_loop", "battery" or "" while flying), `start_pose`.

    ## Arguments

    `world`, `fps` (control rate, Hz), `battery_s`, `observation_width`, `observation_height`,
    `loop_window_s`, `loop_radius_m`, `loop_turn_deg`, `trajectory_dir` (when set, every finished
    flight is written there as `<world>_seed<seed>.json`: start pose, the true x, y of every step,
    distance, time and why it ended; the benchmark draws its maps from these), `render_mode`
    (`"rgb_array"`: `render()` returns the last front-camera frame, for LeRobot's eval videos),
    `camera` (False leaves `pixels` black and skips rendering: for policies that never look, which
    then fly exactly as they would with it).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        world: str = "hallway",
        fps: int = 10,
        battery_s: float = 300.0,
        observation_width: int = 128,
        observation_height: int = 72,
        loop_window_s: float = 20.0,
        loop_radius_m: float = 1.0,
        loop_turn_deg: float = 360.0,
        trajectory_dir: str | None = None,
        render_mode: str | None = "rgb_array",
        camera: bool = True,
    ):
        if fps <= 0:
            raise ValueError(f"fps must be a positive control rate in Hz, got {fps}")
        if battery_s <= 0:
            raise ValueError(f"battery_s must be positive (seconds of flight), got {battery_s}")
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        if min(loop_window_s, loop_radius_m, loop_turn_deg) <= 0:
            raise ValueError("loop_window_s, loop_radius_m and loop_turn_deg must all be positive")
        self.world = world
        self.plan = load_world(world)
        self.fps = fps
        self.battery_s = battery_s
        self.loop_window_s = loop_window_s
        self.loop_radius_m = loop_radius_m
        self.loop_turn_rad = math.radians(loop_turn_deg)
        self.trajectory_dir = Path(trajectory_dir) if trajectory_dir else None
        self.render_mode = render_mode
        self.camera = camera
        self.metadata = {**self.metadata, "render_fps": fps}
        self.sim = Simulator(self.plan, SimConfig(image_width=observation_width, image_height=observation_height),
                             DroneParams(battery_life_s=battery_s))
        self.max_steps = math.ceil(round(battery_s * fps, 6))

        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(ACTION_NAMES),), dtype=np.float32)
        self.observation_space = spaces.Dict({
            "pixels": spaces.Dict({
                "front": spaces.Box(0, 255, shape=(observation_height, observation_width, 3), dtype=np.uint8),
            }),
            "agent_pos": spaces.Box(-np.inf, np.inf, shape=(len(STATE_NAMES),), dtype=np.float32),
            "environment_state": spaces.Box(-np.inf, np.inf, shape=(len(ENVIRONMENT_STATE_NAMES),),
                                            dtype=np.float32),
        })
        self._frame: np.ndarray | None = None
        self._black = np.zeros((observation_height, observation_width, 3), dtype=np.uint8)

    # LeRobot's rollout passes the task to the policy; here it names the building (a world name or
    # a floor-plan file), which is what the privileged baselines need to know.
    @property
    def task(self) -> str:
        return self.world

    @property
    def task_description(self) -> str:
        return self.world

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = options or {}
        if "pose" in options:
            pose = int(options["pose"])
            if not 0 <= pose < len(self.plan.start_poses):
                raise ValueError(f"options['pose'] must be 0-{len(self.plan.start_poses) - 1}, got {pose}")
        elif seed is not None:
            pose = seed % len(self.plan.start_poses)
        else:
            pose = int(self.np_random.integers(len(self.plan.start_poses)))
        self._seed = seed if seed is not None else int(self.np_random.integers(2**31))
        self._pose = pose
        self.sim.reset(pose, airborne=True, seed=self._seed)
        self._steps = 0
        self._distance_m = 0.0
        self._collision = None
        self._end_reason = ""
        state = self.sim.state()
        self._xy_path = [[float(state.position[0]), float(state.position[1])]]
        # (time, x, y, heading turned so far) per step, for the small-loop rule.
        self._turned = 0.0
        self._yaw = state.yaw
        self._history: deque[tuple[float, float, float, float]] = deque()
        self._history.append((0.0, float(state.position[0]), float(state.position[1]), 0.0))
        return self._observation(), self._info()

    def step(self, action):
        action = np.asarray(action, dtype=np.float32).reshape(len(ACTION_NAMES))
        if not np.all(np.isfinite(action)):
            raise ValueError(f"action must be 4 finite numbers {ACTION_NAMES}, got {action}")
        step = self.sim.step(action, 1.0 / self.fps)
        self._steps += 1
        self._distance_m += step.distance_m
        state = self.sim.state()
        x, y = float(state.position[0]), float(state.position[1])
        self._xy_path.append([x, y])
        self._turned += abs(math.remainder(state.yaw - self._yaw, 2 * math.pi))
        self._yaw = state.yaw
        flight_time = self._steps / self.fps
        self._history.append((flight_time, x, y, self._turned))
        while self._history[0][0] < flight_time - self.loop_window_s:
            self._history.popleft()

        terminated = truncated = False
        if step.collision is not None:
            self._collision = step.collision
            self._end_reason, terminated = END_COLLISION, True
        elif self._small_loop():
            self._end_reason, terminated = END_SMALL_LOOP, True
        elif self._steps >= self.max_steps:
            self._end_reason, truncated = END_BATTERY, True
        observation, info = self._observation(), self._info()
        if (terminated or truncated) and self.trajectory_dir is not None:
            self._write_trajectory(info)
        return observation, float(step.distance_m), terminated, truncated, info

    def _small_loop(self) -> bool:
        """The docstring's rule: a full turn within the window without leaving a disc around here."""
        now_t, now_x, now_y, now_turned = self._history[-1]
        for _, x, y, turned in reversed(self._history):
            if math.hypot(x - now_x, y - now_y) > self.loop_radius_m:
                return False
            if now_turned - turned >= self.loop_turn_rad:
                return True
        return False

    def _observation(self) -> dict[str, Any]:
        self._frame = self.sim.render() if self.camera else self._black
        state = self.sim.state()
        return {
            "pixels": {"front": self._frame},
            "agent_pos": self.sim.observation_state(),
            "environment_state": np.array([*state.position, state.yaw], dtype=np.float32),
        }

    def _info(self) -> dict[str, Any]:
        return {
            "distance_m": self._distance_m,
            "flight_time_s": self._steps / self.fps,
            "collided": self._collision is not None,
            "collision_surface": self._collision.surface if self._collision is not None else "",
            "is_success": self._end_reason == END_BATTERY,
            "end_reason": self._end_reason,
            "start_pose": self._pose,
        }

    def _write_trajectory(self, info: dict[str, Any]) -> None:
        start = self.plan.start_poses[self._pose]
        record = {
            **info,
            "world": self.plan.name,
            "seed": self._seed,
            "fps": self.fps,
            "start_pose": {"index": self._pose, "at": list(start.at), "yaw_deg": start.yaw},
            "xy": self._xy_path,
        }
        self.trajectory_dir.mkdir(parents=True, exist_ok=True)
        path = self.trajectory_dir / f"{self.plan.name}_seed{self._seed}.json"
        path.write_text(json.dumps(record))

    def render(self):
        if self.render_mode is None:
            return None
        return self._frame if self._frame is not None else self.sim.render()

    def close(self):
        self.sim.close()


if GYM_ID not in gym.registry:
    gym.register(id=GYM_ID, entry_point=CrashIndoorEnv)
