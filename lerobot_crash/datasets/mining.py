"""Hard-negative mining, the paper's second stage: a trained crash classifier flies the runs instead
of straight lines (``lerobot-crash collect --policy PATH``), and where it still crashes is new data.

The checkpoint is loaded with LeRobot's ``from_pretrained`` and its own saved processors, and each
frame is fed the way ``lerobot-eval`` feeds the ``crash_indoor`` env's observations.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lerobot_crash.datasets.features import CAMERA


class PolicyPilot:
    """A saved policy as a pilot: ``pilot(image, state) -> action``; ``reset()`` before each run."""

    def __init__(self, path: str | Path):
        import torch
        from lerobot.configs.policies import PreTrainedConfig
        from lerobot.envs.utils import preprocess_observation
        from lerobot.policies.factory import get_policy_class, make_pre_post_processors

        import lerobot_crash.plugin  # noqa: F401  (registers crash_classifier, as LeRobot's CLIs do)

        path = Path(path)
        config = PreTrainedConfig.from_pretrained(path)
        config.device = "cpu"
        config.pretrained_path = path
        self.policy = get_policy_class(config.type).from_pretrained(path, config=config).eval()
        self.preprocessor, self.postprocessor = make_pre_post_processors(
            config, pretrained_path=str(path), preprocessor_overrides={"device_processor": {"device": "cpu"}})
        self._to_batch = preprocess_observation
        self._torch = torch

    def reset(self) -> None:
        self.policy.reset()

    def __call__(self, image: np.ndarray, state: np.ndarray) -> np.ndarray:
        observation = self._to_batch({"pixels": {CAMERA: image}, "agent_pos": np.asarray(state, dtype=np.float32)})
        observation["task"] = [""]
        with self._torch.inference_mode():
            action = self.policy.select_action(self.preprocessor(observation))
        return self.postprocessor(action)[0].cpu().numpy().astype(np.float32)
