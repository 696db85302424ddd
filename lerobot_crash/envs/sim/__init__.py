"""The indoor flight simulator: floor plans, worlds, the MuJoCo scene and the simulated AR.Drone.

Knows nothing of LeRobot or of the drone's wire protocol (numpy, mujoco and yaml only).
"""

from lerobot_crash.envs.sim.drone import DroneParams, SensorNoise
from lerobot_crash.envs.sim.floorplan import FloorPlan, FloorPlanError, StartPose
from lerobot_crash.envs.sim.simulator import (
    ACTION_NAMES,
    STATE_NAMES,
    Collision,
    DroneState,
    SimConfig,
    Simulator,
    StepInfo,
)
from lerobot_crash.envs.sim.worlds import TEST_WORLDS, TRAINING_WORLDS, load_world, world_names

__all__ = [
    "ACTION_NAMES", "STATE_NAMES", "TEST_WORLDS", "TRAINING_WORLDS", "Collision", "DroneParams", "DroneState",
    "FloorPlan", "FloorPlanError", "SensorNoise", "SimConfig", "Simulator", "StartPose", "StepInfo",
    "load_world", "world_names",
]
