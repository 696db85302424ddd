"""The best-straight-line baseline: oracle heading, then open loop."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import torch
from torch import Tensor

from lerobot.policies.pretrained import PreTrainedPolicy
from lerobot.utils.constants import OBS_STATE

from lerobot_crash.envs.sim import STATE_NAMES, Simulator, load_world
from lerobot_crash.policies.map_oracle.modeling_map_oracle import tasks_of, true_poses

from .configuration_best_straight import BestStraightConfig
from .heading_search import best_heading

_YAW_ESTIMATE = STATE_NAMES.index("yaw.pos")


class BestStraightPolicy(PreTrainedPolicy):
    """Turn to the heading with the longest free straight flight, then fly straight, eyes closed."""

    config_class = BestStraightConfig
    name = "best_straight"

    def __init__(self, config: BestStraightConfig, **kwargs: Any):
        super().__init__(config)
        config.validate_features()
        self.config = config
        self._sims: dict[str, Simulator] = {}
        # Per drone of the batch: (chosen heading (rad), whether the turn is done); None before the start.
        self._plans: list[list | None] = []
        # (world, start x, y, heading rad, free distance m) of every run flown since the last reset.
        self.chosen: list[tuple[str, float, float, float, float]] = []

    def get_optim_params(self) -> dict:
        return self.parameters()

    def reset(self) -> None:
        self._plans = []

    def forward(self, batch: dict[str, Tensor]) -> tuple[Tensor, dict]:
        raise NotImplementedError("best_straight searches headings in the simulator; it has nothing to learn")

    def predict_action_chunk(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        return self.select_action(batch).unsqueeze(1)

    def heading_for(self, world: str, xy) -> tuple[float, float]:
        """The oracle heading (rad) from xy in a world, and its free distance (m)."""
        if world not in self._sims:
            self._sims[world] = Simulator(load_world(world))
        return best_heading(self._sims[world], xy, self.config.heading_step_deg, self.config.hull_width_m)

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        c = self.config
        poses = true_poses(batch, self.name)
        worlds = tasks_of(batch, len(poses), self.name)
        yaw_estimates = batch[OBS_STATE].detach().to("cpu", torch.float64).numpy()[:, _YAW_ESTIMATE]
        if len(self._plans) != len(poses):
            self._plans = [None] * len(poses)
        actions = np.zeros((len(poses), 4))
        for i, (world, pose) in enumerate(zip(worlds, poses)):
            if self._plans[i] is None:
                heading, distance = self.heading_for(world, pose[:2])
                self._plans[i] = [heading, False]
                self.chosen.append((world, float(pose[0]), float(pose[1]), heading, distance))
            heading, turned = self._plans[i]
            error = math.remainder(heading - yaw_estimates[i], 2 * math.pi)
            if not turned and abs(error) > math.radians(c.heading_tolerance_deg):
                actions[i, 3] = np.clip(c.yaw_gain * error, -1.0, 1.0)
            else:
                self._plans[i][1] = True
                actions[i, 0] = c.speed
        return torch.tensor(actions, dtype=torch.float32)
