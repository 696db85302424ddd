# The paper's "Hallway with chairs": the hallway's floor plan with office chairs as obstacles;
# the drone must find the gaps between chairs and walls, under 1 m in places.
name: hallway_with_chairs
start_poses:
- at: [2.5, 0]
  yaw: 0
- at: [4, -0.3]
  yaw: 5
- at: [15, 0.3]
  yaw: -4
- at: [27.5, 0]
  yaw: 180
- at: [26, 0.3]
  yaw: 176
split: test
description: the hallway with office chairs along it; gaps under 1 m in places
ceiling_height: 2.8
floor:
  texture: carpet
  color: [0.35, 0.33, 0.32]
ceiling:
  texture: plaster
  color: [0.92, 0.92, 0.9]
walls:
- points:
  - [0, -1]
  - [30, -1]
  - [30, 1]
  - [0, 1]
  closed: true
  thickness: 0.15
  material:
    texture: plaster
    color: [0.85, 0.83, 0.76]
glass: []
obstacles:
- type: chair
  at: [6, 0.55]
  yaw: -90
  material:
    texture: fabric
    color: [0.12, 0.12, 0.14]
- type: chair
  at: [9.5, -0.5]
  yaw: 90
  material:
    texture: fabric
    color: [0.12, 0.12, 0.14]
- type: chair
  at: [13, 0.2]
  yaw: 20
  material:
    texture: fabric
    color: [0.12, 0.12, 0.14]
- type: chair
  at: [17, -0.45]
  yaw: 80
  material:
    texture: fabric
    color: [0.12, 0.12, 0.14]
- type: chair
  at: [21, 0.5]
  yaw: -100
  material:
    texture: fabric
    color: [0.12, 0.12, 0.14]
- type: chair
  at: [25, -0.2]
  yaw: 160
  material:
    texture: fabric
    color: [0.12, 0.12, 0.14]
lights:
- at: [3, 0, 2.6]
  intensity: 0.5
- at: [9, 0, 2.6]
  intensity: 0.5
- at: [15, 0, 2.6]
  intensity: 0.5
- at: [21, 0, 2.6]
  intensity: 0.5
- at: [27, 0, 2.6]
  intensity: 0.5
