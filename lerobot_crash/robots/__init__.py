"""LeRobot robots of this plugin (laid out as ``lerobot/robots``)."""
