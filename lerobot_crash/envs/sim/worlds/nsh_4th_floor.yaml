# The paper's "NSH 4th Floor": an office floor with several turns in narrow corridors.
name: nsh_4th_floor
start_poses:
- at: [3, 0.9]
  yaw: 0
- at: [0.9, 8]
  yaw: 90
- at: [14, 5]
  yaw: 90
- at: [29.1, 3]
  yaw: 90
- at: [20, 15.1]
  yaw: 180
split: test
description: 'an office floor: a ring of 1.8 m corridors with a cross corridor and
  a glass-fronted office'
ceiling_height: 2.8
floor:
  texture: carpet
  color: [0.3, 0.34, 0.42]
ceiling:
  texture: plaster
  color: [0.92, 0.92, 0.9]
walls:
- points:
  - [0, 0]
  - [30, 0]
  - [30, 16]
  - [0, 16]
  closed: true
  thickness: 0.15
  material:
    texture: plaster
    color: [0.82, 0.82, 0.8]
- points:
  - [1.8, 1.8]
  - [13.1, 1.8]
  - [13.1, 14.2]
  - [1.8, 14.2]
  closed: true
  thickness: 0.15
  material:
    texture: plaster
    color: [0.75, 0.72, 0.66]
- points:
  - [20, 1.8]
  - [28.2, 1.8]
  - [28.2, 14.2]
  - [14.9, 14.2]
  - [14.9, 1.8]
  - [17, 1.8]
  closed: false
  thickness: 0.15
  material:
    texture: plaster
    color: [0.75, 0.72, 0.66]
glass:
- points:
  - [17, 1.8]
  - [18.5, 1.8]
  - [20, 1.8]
  closed: false
  thickness: 0.02
  height: 2.8
  frame: true
obstacles:
- type: table
  at: [18.5, 3.6]
  yaw: 0.0
  material:
    texture: wood
    color: [0.45, 0.3, 0.18]
- type: chair
  at: [18.5, 4.5]
  yaw: -90
  material:
    texture: wood
    color: [0.45, 0.3, 0.18]
- type: shelf
  at: [16, 6]
  yaw: 90
  material:
    texture: wood
    color: [0.45, 0.3, 0.18]
- type: person
  at: [8, 0.45]
  yaw: 0
  material:
    texture: fabric
    color: [0.5, 0.4, 0.3]
- type: box
  at: [29.55, 8]
  yaw: 0.0
  size: [0.6, 0.6]
  material:
    texture: metal
    color: [0.8, 0.8, 0.78]
- type: shelf
  at: [14.65, 10]
  yaw: 90
  material:
    texture: wood
    color: [0.45, 0.3, 0.18]
lights:
- at: [5, 0.9, 2.6]
  intensity: 0.5
- at: [15, 0.9, 2.6]
  intensity: 0.5
- at: [25, 0.9, 2.6]
  intensity: 0.5
- at: [29.1, 8, 2.6]
  intensity: 0.5
- at: [20, 15.1, 2.6]
  intensity: 0.5
- at: [8, 15.1, 2.6]
  intensity: 0.5
- at: [0.9, 8, 2.6]
  intensity: 0.5
- at: [14, 8, 2.6]
  intensity: 0.5
