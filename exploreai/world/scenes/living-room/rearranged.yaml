# Regression fixture: furniture moved and turned, the lamp pushed against the east wall, a plant added.
base: living-room
version: rearranged
title: Living room, rearranged
changes:
  - move: {object: coffee_table, by: [0.6, 0.0]}
  - rotate: {object: armchair_west, yaw: 45}
  - push_to_wall: {object: floor_lamp, side: east}
  - add: {id: second_plant, category: plant, variant: tall, position: [6.4, 0.6]}
