"""The drone's axes and signs against ROS REP-103 (x forward, y left, z up, yaw counter-clockwise).

The AR.Drone reports in its own body frame, x forward, y right, z down (as ardrone_autonomy converts
it): roll ``phi`` positive right wing down (as REP-103), pitch ``theta`` positive nose up and yaw
``psi`` positive clockwise (both opposite to REP-103). AT*PCMD takes roll > 0 to tilt right, pitch
< 0 to tilt forward, gaz > 0 to climb, yaw > 0 to turn clockwise. Every sign lives here, so the robot
and the virtual drone cannot disagree.
"""

from __future__ import annotations

import math

# m/s^2 per g: the accelerometers report milli-g.
STANDARD_GRAVITY = 9.80665


def vector_to_rep103(x: float, y: float, z: float) -> tuple[float, float, float]:
    """A drone-frame vector (forward, right, down) in REP-103 (forward, left, up); its own inverse."""
    return x, -y, -z


vector_from_rep103 = vector_to_rep103


def angles_to_rep103(theta_mdeg: float, phi_mdeg: float, psi_mdeg: float) -> tuple[float, float, float]:
    """Navdata (theta, phi, psi) in millidegrees -> REP-103 (roll, pitch, yaw) in radians."""
    return (math.radians(phi_mdeg / 1000.0), -math.radians(theta_mdeg / 1000.0),
            -math.radians(psi_mdeg / 1000.0))


def angles_from_rep103(roll: float, pitch: float, yaw: float) -> tuple[float, float, float]:
    """REP-103 (roll, pitch, yaw) in radians -> navdata (theta, phi, psi) in millidegrees, psi in
    [-180000, 180000)."""
    psi = -math.degrees(yaw)
    psi = (psi + 180.0) % 360.0 - 180.0
    return -math.degrees(pitch) * 1000.0, math.degrees(roll) * 1000.0, psi * 1000.0


def pcmd_from_action(x: float, y: float, z: float, yaw: float) -> tuple[float, float, float, float]:
    """DESIGN.md's action (forward, left, up, turn left) -> AT*PCMD (roll, pitch, gaz, yaw)."""
    return -y, -x, z, -yaw


def action_from_pcmd(roll: float, pitch: float, gaz: float, yaw: float) -> tuple[float, float, float, float]:
    """AT*PCMD (roll, pitch, gaz, yaw) -> DESIGN.md's action (x.vel, y.vel, z.vel, yaw.vel)."""
    return -pitch, -roll, gaz, -yaw
