# Outdoor street (7 manifest targets): a two-lane road with sidewalks and street furniture.
name: road
title: Road (outdoor street)
environment: outdoor
bounds: [0, 0, 40, 20]
ground: grass
sun: [0.5, 0.9, 0.2]
ambient: 0.4
areas:
  - {name: road, rect: [0, 7, 40, 13], floor: road}
  - {name: sidewalk_south, rect: [0, 4.5, 40, 7], floor: sidewalk}
  - {name: sidewalk_north, rect: [0, 13, 40, 15.5], floor: sidewalk}
spawn: {position: [6, 10], yaw: 90}
objects:
  - {id: parked_car, category: car, variant: sedan, position: [16, 8.4], yaw: 90}
  - {id: traffic_light, category: traffic_light, variant: pole, position: [24, 6.2], yaw: 0}
  - {id: stop_sign, category: street_sign, variant: stop, position: [10, 14.3], yaw: 180}
  - {id: hydrant, category: hydrant, variant: classic, position: [20, 5.5]}
  - {id: cone_1, category: traffic_cone, variant: tall, position: [28, 11.5]}
  - {id: cone_2, category: traffic_cone, variant: short, position: [30, 11.0]}
  - {id: bench, category: bench, variant: park, position: [32, 14.8], yaw: 180}
