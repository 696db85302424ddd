# The paper's "Wean Hall": short straight stretches connected at 90 degrees.
name: wean_hall
start_poses:
- at: [1.5, 0]
  yaw: 0
- at: [4, 0.3]
  yaw: 5
- at: [7, 3]
  yaw: 90
- at: [10, 6]
  yaw: 0
- at: [13, 9.5]
  yaw: 90
split: test
description: short straight concrete corridors joined at 90 degrees
ceiling_height: 2.8
floor:
  texture: concrete
  color: [0.45, 0.45, 0.43]
ceiling:
  texture: plaster
  color: [0.92, 0.92, 0.9]
walls:
- points:
  - [0, -1.2]
  - [8.2, -1.2]
  - [8.2, 4.8]
  - [14.2, 4.8]
  - [14.2, 10.8]
  - [20, 10.8]
  - [20, 13.2]
  - [11.8, 13.2]
  - [11.8, 7.2]
  - [5.8, 7.2]
  - [5.8, 1.2]
  - [0, 1.2]
  closed: true
  thickness: 0.15
  material:
    texture: concrete
    color: [0.62, 0.6, 0.56]
glass: []
obstacles:
- type: box
  at: [7.8, -0.8]
  yaw: 0.0
  size: [0.5, 0.5]
  height: 1.1
  material:
    texture: metal
    color: [0.3, 0.35, 0.3]
- type: person
  at: [13, 7]
  yaw: 90
  material:
    texture: fabric
    color: [0.25, 0.25, 0.5]
lights:
- at: [3, 0, 2.6]
  intensity: 0.5
- at: [7, 3, 2.6]
  intensity: 0.5
- at: [10, 6, 2.6]
  intensity: 0.5
- at: [13, 9, 2.6]
  intensity: 0.5
- at: [17, 12, 2.6]
  intensity: 0.5
