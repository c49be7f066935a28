# Regression fixture: a car left, a bus became a school bus, the truck moved.
base: parking
version: changed
title: Parking lot, later that day
changes:
  - remove: hatchback
  - swap: {object: city_bus, variant: school}
  - move: {object: box_truck, to: [32, 22]}
