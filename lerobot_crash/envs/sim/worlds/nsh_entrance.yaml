# The paper's "NSH Entrance": a hall with glass walls that opens into an atrium cluttered
# with dining tables and chairs.
name: nsh_entrance
start_poses:
- at: [1, 0]
  yaw: 0
- at: [1.5, 0.8]
  yaw: -5
- at: [2.5, -0.7]
  yaw: 6
- at: [4, 0.3]
  yaw: -2
- at: [6, -0.2]
  yaw: 3
split: test
description: an entrance hall with glass walls opening into an atrium cluttered with
  dining tables and chairs
ceiling_height: 3.2
floor:
  texture: tile
  color: [0.55, 0.5, 0.42]
ceiling:
  texture: plaster
  color: [0.92, 0.92, 0.9]
walls:
- points:
  - [10, 5]
  - [0, 5]
  - [0, -5]
  - [10, -5]
  closed: false
  thickness: 0.15
  material:
    texture: concrete
    color: [0.55, 0.55, 0.52]
- points:
  - [10, -2]
  - [10, -8]
  - [26, -8]
  - [26, 8]
  - [10, 8]
  - [10, 2]
  closed: false
  thickness: 0.15
  material:
    texture: brick
    color: [0.6, 0.35, 0.25]
glass:
- points:
  - [0, -2]
  - [2.5, -2]
  - [5, -2]
  - [7.5, -2]
  - [10, -2]
  closed: false
  thickness: 0.02
  height: 3.2
  frame: true
- points:
  - [0, 2]
  - [2.5, 2]
  - [5, 2]
  - [7.5, 2]
  - [10, 2]
  closed: false
  thickness: 0.02
  height: 3.2
  frame: true
obstacles:
- type: box
  at: [3, 3.5]
  yaw: 0.0
  size: [1.0, 0.6]
  height: 0.8
  material:
    texture: concrete
    color: [0.5, 0.5, 0.48]
- type: box
  at: [7, -3.5]
  yaw: 0.0
  size: [1.0, 0.6]
  height: 0.8
  material:
    texture: concrete
    color: [0.5, 0.5, 0.48]
- type: box
  at: [5, -4]
  yaw: 0.0
  size: [1.0, 0.6]
  height: 0.8
  material:
    texture: concrete
    color: [0.5, 0.5, 0.48]
- type: person
  at: [6, 3.2]
  yaw: 0.0
  material:
    texture: fabric
    color: [0.3, 0.3, 0.35]
- type: table
  at: [13, -5]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [13.75, -5.0]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [13.0, -4.4]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [13, -1.2]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [13.75, -1.2]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [13.0, -0.6]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [12.25, -1.2]
  yaw: 360
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [13.0, -1.8]
  yaw: 450
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [13, 2.6]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [13.75, 2.6]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [13.0, 3.2]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [12.25, 2.6]
  yaw: 360
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [13.0, 2.0]
  yaw: 450
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [13, 6]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [13.75, 6.0]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [13.0, 6.6]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [12.25, 6.0]
  yaw: 360
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [13.0, 5.4]
  yaw: 450
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [16.5, -5]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [17.25, -5.0]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [16.5, -4.4]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [15.75, -5.0]
  yaw: 360
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [16.5, -5.6]
  yaw: 450
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [16.5, 2.6]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [17.25, 2.6]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [16.5, 3.2]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [15.75, 2.6]
  yaw: 360
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [16.5, 2.0]
  yaw: 450
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [16.5, 6]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [17.25, 6.0]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [16.5, 6.6]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [15.75, 6.0]
  yaw: 360
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [16.5, 5.4]
  yaw: 450
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [20, -5]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [20.75, -5.0]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [20.0, -4.4]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [19.25, -5.0]
  yaw: 360
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [20.0, -5.6]
  yaw: 450
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [20, -1.2]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [20.75, -1.2]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [20.0, -0.6]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [19.25, -1.2]
  yaw: 360
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [20.0, -1.8]
  yaw: 450
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [20, 6]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [20.75, 6.0]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [20.0, 6.6]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [23.5, -5]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [24.25, -5.0]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [23.5, -4.4]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [22.75, -5.0]
  yaw: 360
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [23.5, -5.6]
  yaw: 450
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [23.5, -1.2]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [24.25, -1.2]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [23.5, -0.6]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [22.75, -1.2]
  yaw: 360
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [23.5, -1.8]
  yaw: 450
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [23.5, 2.6]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [24.25, 2.6]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [23.5, 3.2]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [22.75, 2.6]
  yaw: 360
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [23.5, 2.0]
  yaw: 450
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: table
  at: [23.5, 6]
  yaw: 0.0
  material:
    texture: wood
    color: [0.6, 0.45, 0.3]
- type: chair
  at: [24.25, 6.0]
  yaw: 180
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [23.5, 6.6]
  yaw: 270
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [22.75, 6.0]
  yaw: 360
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: chair
  at: [23.5, 5.4]
  yaw: 450
  material:
    texture: fabric
    color: [0.55, 0.12, 0.1]
- type: pillar
  at: [14.8, -3.1]
  yaw: 0.0
  size: [0.6, 0.6]
  height: 3.2
  material:
    texture: concrete
    color: [0.7, 0.7, 0.68]
- type: pillar
  at: [14.8, 4.3]
  yaw: 0.0
  size: [0.6, 0.6]
  height: 3.2
  material:
    texture: concrete
    color: [0.7, 0.7, 0.68]
- type: pillar
  at: [21.8, -3.1]
  yaw: 0.0
  size: [0.6, 0.6]
  height: 3.2
  material:
    texture: concrete
    color: [0.7, 0.7, 0.68]
- type: pillar
  at: [21.8, 4.3]
  yaw: 0.0
  size: [0.6, 0.6]
  height: 3.2
  material:
    texture: concrete
    color: [0.7, 0.7, 0.68]
- type: person
  at: [18.3, 0.7]
  yaw: 30
  material:
    texture: fabric
    color: [0.6, 0.2, 0.2]
- type: person
  at: [24.5, -3]
  yaw: -60
  material:
    texture: fabric
    color: [0.2, 0.5, 0.3]
lights:
- at: [2, 0, 3.0]
  intensity: 0.5
- at: [7, 0, 3.0]
  intensity: 0.5
- at: [14, -4, 3.0]
  intensity: 0.5
- at: [14, 4, 3.0]
  intensity: 0.5
- at: [20, -4, 3.0]
  intensity: 0.5
- at: [20, 4, 3.0]
  intensity: 0.5
- at: [24, 0, 3.0]
  intensity: 0.5
- at: [5, 3.5, 3.0]
  intensity: 0.5
