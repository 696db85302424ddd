"""DESIGN.md's crash-dataset schema as LeRobot features.

One episode is one trajectory: a straight run from its start to the collision that ended it. The
camera, state and action features are the ones ``lerobot-record`` writes for ``--robot.type=ardrone``
(built with LeRobot's own ``hw_to_dataset_features``), so a raw flight and the crash dataset made
from it describe the drone the same way; ``crash.*`` and ``next.done`` are added per frame.
"""

from __future__ import annotations

from lerobot.utils.constants import ACTION, OBS_STR
from lerobot.utils.feature_utils import hw_to_dataset_features

from lerobot_crash.envs.sim import ACTION_NAMES, STATE_NAMES

CAMERA = "front"
IMAGE_KEY = f"{OBS_STR}.images.{CAMERA}"
STATE_KEY = f"{OBS_STR}.state"
ACTION_KEY = ACTION
LABEL_KEY = "crash.label"
FRAMES_TO_COLLISION_KEY = "crash.frames_to_collision"
DONE_KEY = "next.done"

# crash.label values (DESIGN.md).
POSITIVE, NEGATIVE, UNLABELED = 1, 0, -1

# The instruction every trajectory follows (LeRobot stores one task string per frame).
TASK = "fly straight until a collision"

# Index of each state float in observation.state.
STATE_INDEX = {name: i for i, name in enumerate(STATE_NAMES)}

# Columns added to meta/episodes: what each trajectory was and what it hit, for the card and for
# LeRobotDataset(..., episode_filter=lambda ep: ep["crash/surface"] == "glass").
EPISODE_COLUMNS = ("crash/world", "crash/surface", "crash/distance_m", "crash/flight_s")


def robot_features(image_height: int, image_width: int, use_videos: bool = True) -> dict[str, dict]:
    """The camera, observation.state and action features of the AR.Drone, as lerobot-record has them."""
    hw = {CAMERA: (image_height, image_width, 3), **{name: float for name in STATE_NAMES}}
    features = hw_to_dataset_features(hw, OBS_STR, use_video=use_videos)
    features.update(hw_to_dataset_features({name: float for name in ACTION_NAMES}, ACTION))
    return features


def crash_features(image_height: int, image_width: int, labeling: dict | None = None) -> dict[str, dict]:
    """The crash dataset's features. ``labeling`` (N+, N-, threshold, worlds: see ``labels.py``) is
    stored with ``crash.label`` in ``meta/info.json``, where LeRobot keeps it through every rewrite."""
    features = robot_features(image_height, image_width)
    features[LABEL_KEY] = {"dtype": "int64", "shape": (1,), "names": None}
    if labeling is not None:
        features[LABEL_KEY]["info"] = dict(labeling)
    features[FRAMES_TO_COLLISION_KEY] = {"dtype": "int64", "shape": (1,), "names": None}
    features[DONE_KEY] = {"dtype": "bool", "shape": (1,), "names": None}
    return features


def labeling_info(features: dict[str, dict]) -> dict:
    """The labeling parameters stored with ``crash.label``; a clear error if the dataset has none."""
    if LABEL_KEY not in features:
        raise ValueError(f"not a crash dataset: it has no {LABEL_KEY!r} feature (features: {', '.join(features)}); "
                         "make one with `lerobot-crash collect` or `lerobot-crash label`")
    return dict(features[LABEL_KEY].get("info") or {})
