"""The paper's learner and its baselines as LeRobot policies (`lerobot/policies` layout).

Each sub-package registers its `--policy.type` when imported (see `lerobot_crash.plugin`).
`crash_classifier.crash_processing` holds what every crash-dataset policy shares: the processor
that carries `crash.*` through LeRobot's preprocessing and the backbone's image normalisation.
"""
