# Low-poly city block (9 manifest targets): three buildings, trees and street furniture.
name: city
title: City block (low-poly)
environment: outdoor
bounds: [0, 0, 50, 40]
ground: grass
sun: [0.3, 0.9, 0.4]
ambient: 0.42
areas:
  - {name: avenue, rect: [0, 18, 50, 24], floor: road}
  - {name: plaza, rect: [0, 24, 50, 28], floor: sidewalk}
  - {name: sidewalk, rect: [0, 15, 50, 18], floor: sidewalk}
spawn: {position: [6, 21], yaw: 90}
objects:
  - {id: office_block, category: building, variant: block, position: [12, 34], yaw: 180}
  - {id: tower, category: building, variant: tower, position: [30, 34], yaw: 180}
  - {id: house, category: building, variant: house, position: [40, 8], yaw: 0}
  - {id: oak, category: tree, variant: round, position: [20, 26.5]}
  - {id: pine, category: tree, variant: conifer, position: [22, 9]}
  - {id: plaza_bench, category: bench, variant: stone, position: [26, 26.8], yaw: 180}
  - {id: hydrant, category: hydrant, variant: pillar, position: [15, 16.2]}
  - {id: info_sign, category: street_sign, variant: info, position: [33, 16.3], yaw: 0}
  - {id: parked_hatchback, category: car, variant: hatchback, position: [8, 10], yaw: 30}
