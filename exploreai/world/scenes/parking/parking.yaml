# Vehicle scene (5 manifest targets) in the spirit of the paper's BeamNG run: a parking lot.
name: parking
title: Parking lot (vehicles)
environment: outdoor
bounds: [0, 0, 40, 30]
ground: asphalt
sun: [0.4, 0.85, -0.3]
ambient: 0.42
areas:
  - {name: lot, rect: [2, 2, 38, 28], floor: parking_lot}
spawn: {position: [4, 15], yaw: 90}
objects:
  - {id: sedan, category: car, variant: sedan, position: [14, 9], yaw: 0}
  - {id: hatchback, category: car, variant: hatchback, position: [22, 21], yaw: 180}
  - {id: box_truck, category: truck, variant: box, position: [30, 9], yaw: 0}
  - {id: pickup, category: truck, variant: pickup, position: [12, 22], yaw: 90}
  - {id: city_bus, category: bus, variant: city, position: [26, 15], yaw: 90}
