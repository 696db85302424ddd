# The paper's "Glass Door": a corridor with a corner that has transparent doors. Flying on
# straight through the corner hits the glass; the corridor turns left there.
name: glass_door
start_poses:
- at: [2, 0]
  yaw: 0
- at: [5, 0.4]
  yaw: 4
- at: [8, -0.4]
  yaw: -3
- at: [15.2, 10]
  yaw: -90
- at: [15.2, 7]
  yaw: -88
split: test
description: a corridor whose corner is closed by transparent doors; the corridor
  turns left there
ceiling_height: 2.8
floor:
  texture: tile
  color: [0.6, 0.58, 0.55]
ceiling:
  texture: plaster
  color: [0.92, 0.92, 0.9]
walls:
- points:
  - [16.4, 1.2]
  - [16.4, 12]
  - [14, 12]
  - [14, 1.2]
  - [0, 1.2]
  - [0, -1.2]
  - [16.4, -1.2]
  closed: false
  thickness: 0.15
  material:
    texture: plaster
    color: [0.78, 0.8, 0.82]
- points:
  - [16.4, -1.2]
  - [16.4, -5]
  - [24, -5]
  - [24, 1.2]
  - [16.4, 1.2]
  closed: false
  thickness: 0.15
  material:
    texture: wood
    color: [0.55, 0.4, 0.25]
glass:
- points:
  - [16.4, -1.2]
  - [16.4, 1.2]
  closed: false
  thickness: 0.02
  height: 2.8
  frame: true
obstacles:
- type: table
  at: [20, -2]
  yaw: 0.0
  material:
    texture: wood
    color: [0.45, 0.3, 0.18]
- type: shelf
  at: [23.7, -2]
  yaw: 90
  material:
    texture: wood
    color: [0.45, 0.3, 0.18]
- type: person
  at: [19, -0.3]
  yaw: 180
  material:
    texture: fabric
    color: [0.2, 0.3, 0.6]
- type: box
  at: [21.5, 0.3]
  yaw: 0.0
  material:
    texture: concrete
    color: [0.6, 0.55, 0.5]
lights:
- at: [3, 0, 2.6]
  intensity: 0.5
- at: [8, 0, 2.6]
  intensity: 0.5
- at: [13, 0, 2.6]
  intensity: 0.5
- at: [15.2, 5, 2.6]
  intensity: 0.5
- at: [15.2, 10, 2.6]
  intensity: 0.5
- at: [20, -2, 2.6]
  intensity: 0.5
