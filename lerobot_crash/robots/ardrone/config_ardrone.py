from __future__ import annotations

from dataclasses import dataclass

from lerobot.robots.config import RobotConfig

# Keys a teleoperator may add to an action, with value 1.0, to ask for a flight manoeuvre once
# (the drone_keyboard teleop does, on its take-off / land / emergency keys).
TAKEOFF = "flight.takeoff"
LAND = "flight.land"
EMERGENCY = "flight.emergency"
FLIGHT_COMMANDS = (TAKEOFF, LAND, EMERGENCY)

VIDEO_RESOLUTIONS = ("360p", "720p")
CAMERAS = ("front", "bottom")
ON_LINK_LOSS = ("land", "hover")


@RobotConfig.register_subclass("ardrone")
@dataclass
class ARDroneConfig(RobotConfig):
    """A Parrot AR.Drone 2.0 over Wi-Fi (or ``lerobot-crash virtual-drone`` on this machine)."""

    # The drone's address on its own Wi-Fi network (127.0.0.1 for a virtual drone here).
    ip: str = "192.168.1.1"
    # The drone's ports: AT commands (UDP), navdata (UDP), video (TCP), configuration dump (TCP).
    at_port: int = 5556
    navdata_port: int = 5554
    video_port: int = 5555
    control_port: int = 5559

    # Stream the drone encodes: 360p (640 x 360) or 720p (1280 x 720, the paper's camera).
    video_resolution: str = "360p"
    # Size the image is delivered at in observations (16:9 like the stream; resized if different).
    image_width: int = 640
    image_height: int = 360
    # Which camera streams: the front one (the paper's) or the downward one. Also the observation key.
    camera: str = "front"

    # Flight envelope written to the drone, the paper's drone as the simulator models it: tilt (deg)
    # for full forward/sideways command, vertical speed (m/s) and yaw rate (deg/s) for full command.
    max_tilt_deg: float = 12.0
    max_vertical_speed: float = 0.7
    max_yaw_rate_deg: float = 100.0
    # Altitude (m) held after take-off (the drone rises to about 1 m by itself), and the ceiling (m).
    flight_height_m: float = 1.0
    max_altitude_m: float = 3.0
    # Indoor flight (firmware's indoor limits and controller) with the indoor safety hull (the paper's).
    outdoor: bool = False
    outdoor_hull: bool = False
    # Navdata demo mode (about 15 Hz) or full navdata (about 200 Hz).
    navdata_demo: bool = True

    # Take off as soon as connect() is done (otherwise take off with the teleop's key or take_off()).
    takeoff_on_connect: bool = False
    # Without navdata for this long (s) the link is stale: the robot lands ("land") or hovers ("hover").
    link_timeout_s: float = 1.5
    on_link_loss: str = "land"
    # Without a new action for this long (s), e.g. a stalled control loop, the drone hovers.
    action_timeout_s: float = 0.5
    # How long (s) connect() waits for navdata and video, and take-off / landing for the drone.
    connect_timeout_s: float = 10.0
    flight_timeout_s: float = 10.0

    def __post_init__(self):
        super().__post_init__()
        for name, value, choices in (("video_resolution", self.video_resolution, VIDEO_RESOLUTIONS),
                                     ("camera", self.camera, CAMERAS),
                                     ("on_link_loss", self.on_link_loss, ON_LINK_LOSS)):
            if value not in choices:
                raise ValueError(f"--robot.{name}={value!r}: choose one of {', '.join(choices)}")
        limits = (("max_tilt_deg", self.max_tilt_deg, 0.0, 30.0),  # the firmware's bounds
                  ("max_vertical_speed", self.max_vertical_speed, 0.2, 2.0),
                  ("max_yaw_rate_deg", self.max_yaw_rate_deg, 40.0, 350.0),
                  ("flight_height_m", self.flight_height_m, 0.3, self.max_altitude_m),
                  ("max_altitude_m", self.max_altitude_m, 0.5, 100.0))
        for name, value, low, high in limits:
            if not low <= value <= high:
                raise ValueError(f"--robot.{name}={value}: must lie in [{low}, {high}]")
        if self.image_width <= 0 or self.image_height <= 0 or self.image_width % 2 or self.image_height % 2:
            raise ValueError(f"--robot.image_width/height={self.image_width}x{self.image_height}: "
                             "must be positive and even")
        for name in ("link_timeout_s", "action_timeout_s", "connect_timeout_s", "flight_timeout_s"):
            if getattr(self, name) <= 0:
                raise ValueError(f"--robot.{name}={getattr(self, name)}: must be positive")
