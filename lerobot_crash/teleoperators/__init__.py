"""LeRobot teleoperators of this plugin (laid out as ``lerobot/teleoperators``)."""
