"""The AR.Drone 2.0 wire protocol: AT commands, navdata, PaVE video and the links that carry them.

Knows nothing of LeRobot; the robot (``lerobot_crash.robots.ardrone``) and the virtual drone
(``lerobot_crash.virtual_drone``) both build on it.
"""
