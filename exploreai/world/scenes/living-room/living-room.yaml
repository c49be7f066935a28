# A single furnished living room in the spirit of AI2-THOR FloorPlan203 (10 manifest targets).
name: living-room
title: Living room (single furnished room)
environment: indoor
bounds: [0, 0, 7, 6]
ceiling: 2.8
areas:
  - {name: living, rect: [0, 0, 7, 6], floor: floor_wood}
  - {name: rug, rect: [2.2, 3.0, 4.8, 4.6], floor: carpet}
walls:
  - {path: [[0, 0], [7, 0], [7, 6], [0, 6], [0, 0]], material: plaster, height: 2.8}
spawn: {position: [3.5, 0.8], yaw: 0}
objects:
  - {id: tv_stand, category: cabinet, variant: low, position: [3.5, 5.6], yaw: 180}
  - {id: tv, category: tv, variant: flat, on: {object: tv_stand}}
  - {id: sofa, category: sofa, variant: classic, position: [3.5, 2.2], yaw: 0}
  - {id: coffee_table, category: table, variant: round, position: [3.5, 3.8]}
  - {id: armchair_west, category: chair, variant: armchair, position: [1.4, 3.8], yaw: 90}
  - {id: armchair_east, category: chair, variant: armchair, position: [5.6, 3.8], yaw: 270}
  - {id: bookcase, category: shelf, variant: bookcase, position: [0.3, 1.6], yaw: 90}
  - {id: floor_lamp, category: lamp, variant: floor, position: [6.4, 5.4]}
  - {id: plant, category: plant, variant: potted, position: [0.6, 5.4]}
  - {id: painting, category: picture_frame, variant: landscape, position: [6.9, 2.4], yaw: 270, elevation: 1.3}
