"""A virtual AR.Drone 2.0: the simulator behind the drone's ports and wire protocol.

``lerobot-crash virtual-drone`` runs one; ``VirtualDrone`` starts one in-process (see ``server.py``).
The robot never imports this package: it only meets it over sockets, as it meets a real drone.
"""

from lerobot_crash.virtual_drone.server import Faults, VirtualDrone, VirtualDroneConfig

__all__ = ["Faults", "VirtualDrone", "VirtualDroneConfig"]
