"""``lerobot-crash record``: LeRobot's own ``record()`` with Algorithm 1 as the autopilot.

Every ``lerobot-record`` flag works (``--robot.type=ardrone`` for a real or virtual AR.Drone). The
autopilot is the teleop action step of the record loop: it sees each observation there and replaces
the keyboard's action with Algorithm 1's, while ``--teleop.type=drone_keyboard`` stays the safety
pilot: any flight key (or c) takes control, c hands it back (Algorithm 1 then starts again from
where the drone is). Take-off, land and emergency keys always reach the drone. One episode is one
flight; the recording is raw (every frame, returns included), as lerobot-record's is: make the crash
dataset from it with ``lerobot-crash label``.

Defaults added when not given: ``--dataset.episode_time_s=300`` (the battery's 5 minutes),
``--dataset.single_task`` (Algorithm 1), and for the AR.Drone and its keyboard
``--robot.takeoff_on_connect=true`` and ``--teleop.start_in_control=false`` (the autopilot flies
from the first frame).
"""

from __future__ import annotations

import contextlib
import sys
import time
from typing import Any

import numpy as np
from lerobot.processor import ProcessorStep, RobotProcessorPipeline, TransitionKey
from lerobot.processor.converters import robot_action_observation_to_transition, transition_to_robot_action

from lerobot_crash.datasets.algorithm1 import Algorithm1, Phase
from lerobot_crash.datasets.writer import quiet_video_logs
from lerobot_crash.envs.sim import ACTION_NAMES, STATE_NAMES

TASK = "fly straight until a collision, back off, return to the start, repeat (Algorithm 1)"
DEFAULTS = {
    "--dataset.episode_time_s": "300",
    "--dataset.single_task": TASK,
}
# Defaults for the AR.Drone and its keyboard, added when those are the ones flying.
ARDRONE_DEFAULTS = {"--robot.takeoff_on_connect": "true"}
DRONE_KEYBOARD_DEFAULTS = {"--teleop.start_in_control": "false"}
TAKEOFF = "flight.takeoff"
# The teleoperator that can take control from the autopilot and hand it back (``in_control``).
SAFETY_PILOT = "drone_keyboard"
# Ask for a take-off again at most this often (s) while waiting on the floor for one.
TAKEOFF_RETRY_S = 3.0


class Algorithm1Autopilot(ProcessorStep):
    """The teleop action step: Algorithm 1's action unless the safety pilot is in control.

    ``pilot`` is the teleoperator (anything with ``in_control``); it is set when record() makes it.
    """

    def __init__(self, fps: int, algorithm: Algorithm1 | None = None):
        self.dt = 1.0 / fps
        self.algorithm = algorithm or Algorithm1()
        self.pilot = None
        self._pilot_flew = False
        self._takeoff_asked_at = -np.inf

    def __call__(self, transition):
        action = transition[TransitionKey.ACTION]
        observation = transition[TransitionKey.OBSERVATION]
        if self.pilot is None or self.pilot.in_control:
            self._pilot_flew = True
            return transition
        alg = self.algorithm
        state = np.array([observation[name] for name in STATE_NAMES], dtype=np.float32)
        take_off_altitude = alg.config.take_off_altitude_m
        if self._pilot_flew or (alg.phase is Phase.DONE and state[STATE_NAMES.index("z.pos")] >= take_off_altitude):
            alg.reset()  # handed back, or flying again after a crash it could not recover from
            self._pilot_flew = False
        step = alg.step(state, self.dt)
        out: dict[str, Any] = {k: v for k, v in action.items() if k.startswith("flight.")}
        out.update(zip(ACTION_NAMES, (float(v) for v in step.action)))
        landed = state[STATE_NAMES.index("z.pos")] < alg.config.floor_altitude_m
        if step.phase is Phase.TAKE_OFF and landed and time.monotonic() - self._takeoff_asked_at > TAKEOFF_RETRY_S:
            out[TAKEOFF] = 1.0
            self._takeoff_asked_at = time.monotonic()
        transition = dict(transition)
        transition[TransitionKey.ACTION] = out
        return transition

    def transform_features(self, features):
        return features


def autopilot_processor(autopilot: Algorithm1Autopilot) -> RobotProcessorPipeline:
    """LeRobot's teleop action pipeline ((action, observation) -> action) with the autopilot in it."""
    return RobotProcessorPipeline(steps=[autopilot], to_transition=robot_action_observation_to_transition,
                                  to_output=transition_to_robot_action, name="algorithm1_autopilot")


@contextlib.contextmanager
def _pilot_for(autopilot: Algorithm1Autopilot):
    """Hand the teleoperator that record() makes to the autopilot (record() keeps it to itself)."""
    from lerobot.scripts import lerobot_record

    make = lerobot_record.make_teleoperator_from_config

    def make_and_hand_over(config):
        autopilot.pilot = make(config)
        return autopilot.pilot

    lerobot_record.make_teleoperator_from_config = make_and_hand_over
    try:
        yield
    finally:
        lerobot_record.make_teleoperator_from_config = make


def with_defaults(argv: list[str]) -> list[str]:
    """argv plus the defaults above for what it does not set."""
    given = dict(a.split("=", 1) if "=" in a else (a, "") for a in argv if a.startswith("--"))
    defaults = dict(DEFAULTS)
    if given.get("--robot.type") == "ardrone":
        defaults.update(ARDRONE_DEFAULTS)
    if given.get("--teleop.type") == SAFETY_PILOT:
        defaults.update(DRONE_KEYBOARD_DEFAULTS)
    return list(argv) + [f"{k}={v}" for k, v in defaults.items() if k not in given]


def main(argv: list[str] | None = None) -> int:
    import draccus
    from lerobot.scripts import lerobot_record
    from lerobot.utils.import_utils import register_third_party_plugins

    register_third_party_plugins()  # --robot.type=ardrone, --teleop.type=drone_keyboard
    quiet_video_logs()
    args = with_defaults(sys.argv[1:] if argv is None else argv)
    try:
        cfg = draccus.parse(lerobot_record.RecordConfig, args=args)
    except (draccus.utils.DecodingError, ValueError) as exc:
        print(f"lerobot-crash record: {exc}", file=sys.stderr)
        return 2
    if cfg.teleop is None or cfg.teleop.type != SAFETY_PILOT:
        print(f"lerobot-crash record: --teleop.type={getattr(cfg.teleop, 'type', None)} cannot be the safety pilot: "
              f"use --teleop.type={SAFETY_PILOT}", file=sys.stderr)
        return 1
    autopilot = Algorithm1Autopilot(cfg.dataset.fps)
    try:
        with _pilot_for(autopilot):
            lerobot_record.record(cfg, teleop_action_processor=autopilot_processor(autopilot))
    except (ConnectionError, TimeoutError, ValueError) as exc:
        print(f"lerobot-crash record: {exc}", file=sys.stderr)
        return 1
    return 0
