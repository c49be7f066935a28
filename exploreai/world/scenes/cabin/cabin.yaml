# Room-scale cabin (31 manifest targets): living room, kitchen, bedroom and study joined by
# doors; much of the furniture stands against walls and some is partly hidden behind other
# furniture, as in the paper's Urban Furnished Cabin.
name: cabin
title: Cabin (four rooms, furniture against walls and partly hidden)
environment: indoor
bounds: [0, 0, 12, 9]
ceiling: 2.7
areas:
  - {name: living, rect: [0, 0, 7, 5], floor: floor_wood}
  - {name: kitchen, rect: [7, 0, 12, 5], floor: floor_tiles}
  - {name: bedroom, rect: [0, 5, 6, 9], floor: carpet}
  - {name: study, rect: [6, 5, 12, 9], floor: floor_dark}
walls:
  - {path: [[0, 0], [12, 0], [12, 9], [0, 9], [0, 0]], material: plaster, height: 2.7}
  # living | kitchen, with a wide opening
  - {path: [[7, 0], [7, 5]], material: plaster_green, height: 2.7, doors: [{at: 2.5, width: 1.6}]}
  # south rooms | north rooms
  - {path: [[0, 5], [12, 5]], material: plaster_blue, height: 2.7, doors: [{at: 3.0, width: 1.1}, {at: 9.0, width: 1.1}]}
  # bedroom | study
  - {path: [[6, 5], [6, 9]], material: plaster_blue, height: 2.7, doors: [{at: 2.0, width: 1.0}]}
spawn: {position: [3.5, 2.5], yaw: 0}
objects:
  # living room (10)
  - {id: sofa, category: sofa, variant: sectional, position: [2.0, 0.6], yaw: 0, group: living_set}
  - {id: armchair, category: chair, variant: armchair, position: [5.0, 1.0], yaw: 315, group: living_set}
  - {id: coffee_table, category: table, variant: round, position: [2.4, 2.6], group: living_set}
  - {id: tv_stand, category: cabinet, variant: low, position: [5.0, 4.6], yaw: 180}
  - {id: tv, category: tv, variant: flat, on: {object: tv_stand}}
  - {id: floor_lamp, category: lamp, variant: floor, position: [0.4, 4.55]}
  - {id: plant_living, category: plant, variant: potted, position: [6.45, 4.45]}
  - {id: bookcase, category: shelf, variant: bookcase, position: [0.3, 2.6], yaw: 90}
  - {id: painting_living, category: picture_frame, variant: landscape, position: [6.9, 3.8], yaw: 270, elevation: 1.3}
  - {id: painting_sofa, category: picture_frame, variant: portrait, position: [4.6, 0.1], yaw: 0, elevation: 1.2}
  # kitchen (10)
  - {id: dining_table, category: table, variant: square, position: [9.5, 2.5], group: dining_set}
  - {id: chair_k1, category: chair, variant: ladder, position: [8.7, 2.5], yaw: 90, group: dining_set}
  - {id: chair_k2, category: chair, variant: ladder, position: [10.3, 2.5], yaw: 270, group: dining_set}
  - {id: chair_k3, category: chair, variant: ladder, position: [9.5, 1.7], yaw: 0, group: dining_set}
  - {id: chair_k4, category: chair, variant: ladder, position: [9.5, 3.3], yaw: 180, group: dining_set}
  - {id: pantry, category: cabinet, variant: tall, position: [11.65, 4.2], yaw: 270}
  - {id: sideboard, category: cabinet, variant: low, position: [9.5, 0.32], yaw: 0}
  - {id: plant_kitchen, category: plant, variant: tall, position: [11.55, 0.45]}
  - {id: wine_bottle, category: bottle, variant: wine, on: {object: dining_table, offset: [0.2, 0.1]}}
  - {id: water_glass, category: glass, variant: tumbler, on: {object: dining_table, offset: [-0.2, -0.15]}}
  # bedroom (6)
  - {id: bed, category: bed, variant: double, position: [1.2, 7.4], yaw: 90}
  - {id: nightstand, category: cabinet, variant: low, position: [3.3, 8.65], yaw: 180}
  - {id: bedside_lamp, category: lamp, variant: desk, on: {object: nightstand, offset: [0.4, 0.0]}}
  - {id: wardrobe, category: cabinet, variant: tall, position: [5.6, 6.3], yaw: 270}
  - {id: painting_bed, category: picture_frame, variant: portrait, position: [0.1, 6.1], yaw: 90, elevation: 1.3}
  - {id: reading_chair, category: chair, variant: armchair, position: [4.6, 8.2], yaw: 200}
  # study (5)
  - {id: study_bookcase, category: shelf, variant: bookcase, position: [11.7, 7.0], yaw: 270}
  - {id: desk, category: table, variant: square, position: [8.5, 8.3]}
  - {id: desk_chair, category: chair, variant: ladder, position: [8.5, 7.5], yaw: 0}
  - {id: old_tv, category: tv, variant: crt, on: {object: desk, offset: [0.0, 0.1]}}
  - {id: stool_study, category: stool, variant: square, position: [10.6, 8.55]}
