"""LeRobot's own command-line tools know this plugin's types right after install, with no extra flag."""

import functools
import re
import subprocess
import sys
from pathlib import Path

import pytest


@functools.cache
def help_text(cli: str) -> str:
    exe = Path(sys.executable).parent / cli  # the virtual environment's own entry point
    assert exe.exists(), f"{cli} is not installed next to {sys.executable}"
    done = subprocess.run([str(exe), "--help"], capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


def choices(cli: str, flag: str) -> set[str]:
    found = re.search(re.escape(flag) + r" \{([^}]*)\}", help_text(cli))
    assert found, f"{cli} --help has no {flag} choice list"
    return set(found.group(1).split(","))


@pytest.mark.parametrize(
    "cli, flag, registered",
    [
        ("lerobot-train", "--policy.type", "crash_classifier"),
        ("lerobot-train", "--env.type", "crash_indoor"),
        ("lerobot-eval", "--policy.type", "crash_classifier"),
        ("lerobot-eval", "--env.type", "crash_indoor"),
        ("lerobot-record", "--robot.type", "ardrone"),
        ("lerobot-record", "--teleop.type", "drone_keyboard"),
        ("lerobot-teleoperate", "--robot.type", "ardrone"),
        ("lerobot-teleoperate", "--teleop.type", "drone_keyboard"),
    ],
)
def test_lerobot_cli_lists_the_registered_type(cli, flag, registered):
    assert registered in choices(cli, flag)
