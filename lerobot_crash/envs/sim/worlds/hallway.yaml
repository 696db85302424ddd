# The paper's "Hallway": a narrow (2 m) dead-end straight corridor. The drone has to keep to the
# centre and, at a dead end, turn and fly back; this world tests long flights.
name: hallway
split: test
description: a 2 m wide, 30 m long dead-end corridor with plain walls
ceiling_height: 2.8
floor: {texture: carpet, color: [0.35, 0.33, 0.32]}
ceiling: {texture: plaster, color: [0.92, 0.92, 0.9]}
walls:
  - points: [[0, -1], [30, -1], [30, 1], [0, 1]]
    closed: true
    thickness: 0.15
    material: {texture: plaster, color: [0.85, 0.83, 0.76]}
lights:
  - {at: [3, 0, 2.6], intensity: 0.5}
  - {at: [9, 0, 2.6], intensity: 0.5}
  - {at: [15, 0, 2.6], intensity: 0.5}
  - {at: [21, 0, 2.6], intensity: 0.5}
  - {at: [27, 0, 2.6], intensity: 0.5}
start_poses:
  - {at: [2.5, 0.0], yaw: 0}
  - {at: [6.0, 0.3], yaw: 8}
  - {at: [15.0, -0.3], yaw: -6}
  - {at: [24.0, 0.0], yaw: 180}
  - {at: [27.5, 0.2], yaw: 172}
