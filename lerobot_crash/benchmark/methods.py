"""The methods of Table 1 as LeRobot policies, and checkpoints for the ones with nothing to train."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from lerobot_crash.benchmark import paper


@dataclass(frozen=True)
class Method:
    policy_type: str  # the --policy.type
    label: str  # the row of our table
    paper_row: str  # the row of the paper's table it is compared with
    trained: bool  # whether its checkpoint comes from lerobot-train (else the benchmark writes one)
    looks: bool  # whether it reads the camera (else its runs are flown without rendering)


BEST_STRAIGHT = Method("best_straight", "Best straight (oracle heading)", paper.BEST_STRAIGHT, trained=False,
                       looks=False)
DEPTH_PREDICTION = Method("depth_prediction", "Depth prediction", paper.DEPTH_PREDICTION, trained=True, looks=True)
LEARNED = Method("crash_classifier", "Learned policy (crash classifier)", paper.OUR_METHOD, trained=True, looks=True)
MAP_ORACLE = Method("map_oracle", "Map oracle (privileged: knows map and pose; stands in for the human)",
                    paper.HUMAN, trained=False, looks=False)
# Table order, as the paper's rows.
METHODS = (BEST_STRAIGHT, DEPTH_PREDICTION, LEARNED, MAP_ORACLE)


def write_baseline_checkpoint(method: Method, out_dir: Path, fps: int) -> Path:
    """Save an untrained baseline as a LeRobot checkpoint (config, weights, processors) that
    `lerobot-eval --policy.path` loads like a trained one; its features are crash_indoor's."""
    from lerobot.envs.utils import env_to_policy_features
    from lerobot.policies.factory import get_policy_class, make_policy_config, make_pre_post_processors
    from lerobot.utils.constants import ACTION

    import lerobot_crash.plugin  # noqa: F401  (registers the policy types)
    from lerobot_crash.envs.configs import CrashIndoorEnvConfig

    overrides = {"fps": fps} if method.policy_type == MAP_ORACLE.policy_type else {}
    config = make_policy_config(method.policy_type, device="cpu", push_to_hub=False, **overrides)
    features = env_to_policy_features(CrashIndoorEnvConfig())
    config.output_features = {key: ft for key, ft in features.items() if key == ACTION}
    config.input_features = {key: ft for key, ft in features.items() if key != ACTION}
    policy = get_policy_class(method.policy_type)(config)
    out_dir.mkdir(parents=True, exist_ok=True)
    policy.save_pretrained(out_dir)
    preprocessor, postprocessor = make_pre_post_processors(config)
    preprocessor.save_pretrained(out_dir)
    postprocessor.save_pretrained(out_dir)
    return out_dir
