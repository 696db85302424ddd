"""The module LeRobot imports for this distribution (see pyproject.toml): registers everything."""

import lerobot_crash.plugin  # noqa: F401
