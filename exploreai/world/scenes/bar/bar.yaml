# Dense indoor bar (63 manifest targets): counter with stools and glasses, four shelves of
# bottles behind the bar, six table sets with three chairs each.
name: bar
title: 'Indoor bar (dense: counter, stools, tables, chairs, shelves of bottles)'
environment: indoor
bounds: [0, 0, 14, 10]
ceiling: 3.2
areas: [{name: hall, rect: [0, 0, 14, 10], floor: floor_dark}, {name: behind_bar,
    rect: [0, 7.8, 14, 10], floor: floor_tiles}]
walls: [{path: [[0, 0], [14, 0], [14, 10], [0, 10], [0, 0]], material: brick, height: 3.2}]
spawn:
  position: [4.75, 0.6]
  yaw: 0
objects:
  - {id: counter, category: bar_counter, variant: straight, position: [7.0, 7.3], yaw: 180, group: counter_set}
  - {id: stool_1, category: stool, variant: square, position: [5.6, 6.35], group: counter_set}
  - {id: stool_2, category: stool, variant: round, position: [6.16, 6.35], group: counter_set}
  - {id: stool_3, category: stool, variant: round, position: [6.72, 6.35], group: counter_set}
  - {id: stool_4, category: stool, variant: square, position: [7.28, 6.35], group: counter_set}
  - {id: stool_5, category: stool, variant: round, position: [7.84, 6.35], group: counter_set}
  - {id: stool_6, category: stool, variant: round, position: [8.4, 6.35], group: counter_set}
  - {id: glass_1, category: glass, variant: wine, 'on': {object: counter, level: 0, offset: [-1.2, 0.1]}}
  - {id: glass_2, category: glass, variant: tumbler, 'on': {object: counter, level: 0, offset: [-0.4, 0.1]}}
  - {id: glass_3, category: glass, variant: wine, 'on': {object: counter, level: 0, offset: [0.4, 0.1]}}
  - {id: glass_4, category: glass, variant: tumbler, 'on': {object: counter, level: 0, offset: [1.2, 0.1]}}
  - {id: shelf_1, category: shelf, variant: bottle_rack, position: [2.2, 9.69], yaw: 180, group: shelf_set_1}
  - {id: bottle_1_1, category: bottle, variant: wine, 'on': {object: shelf_1, level: 1, offset: [-0.5, 0.0]}}
  - {id: bottle_1_2, category: bottle, variant: beer, 'on': {object: shelf_1, level: 1, offset: [0.0, 0.0]}}
  - {id: bottle_1_3, category: bottle, variant: wine, 'on': {object: shelf_1, level: 1, offset: [0.5, 0.0]}}
  - {id: bottle_1_4, category: bottle, variant: beer, 'on': {object: shelf_1, level: 2, offset: [-0.5, 0.0]}}
  - {id: bottle_1_5, category: bottle, variant: wine, 'on': {object: shelf_1, level: 2, offset: [0.0, 0.0]}}
  - {id: bottle_1_6, category: bottle, variant: beer, 'on': {object: shelf_1, level: 2, offset: [0.5, 0.0]}}
  - {id: shelf_2, category: shelf, variant: bottle_rack, position: [5.0, 9.69], yaw: 180, group: shelf_set_2}
  - {id: bottle_2_1, category: bottle, variant: beer, 'on': {object: shelf_2, level: 1, offset: [-0.5, 0.0]}}
  - {id: bottle_2_2, category: bottle, variant: wine, 'on': {object: shelf_2, level: 1, offset: [0.0, 0.0]}}
  - {id: bottle_2_3, category: bottle, variant: beer, 'on': {object: shelf_2, level: 1, offset: [0.5, 0.0]}}
  - {id: bottle_2_4, category: bottle, variant: wine, 'on': {object: shelf_2, level: 2, offset: [-0.5, 0.0]}}
  - {id: bottle_2_5, category: bottle, variant: beer, 'on': {object: shelf_2, level: 2, offset: [0.0, 0.0]}}
  - {id: bottle_2_6, category: bottle, variant: wine, 'on': {object: shelf_2, level: 2, offset: [0.5, 0.0]}}
  - {id: shelf_3, category: shelf, variant: bottle_rack, position: [9.0, 9.69], yaw: 180, group: shelf_set_3}
  - {id: bottle_3_1, category: bottle, variant: wine, 'on': {object: shelf_3, level: 1, offset: [-0.5, 0.0]}}
  - {id: bottle_3_2, category: bottle, variant: beer, 'on': {object: shelf_3, level: 1, offset: [0.0, 0.0]}}
  - {id: bottle_3_3, category: bottle, variant: wine, 'on': {object: shelf_3, level: 1, offset: [0.5, 0.0]}}
  - {id: bottle_3_4, category: bottle, variant: beer, 'on': {object: shelf_3, level: 2, offset: [-0.5, 0.0]}}
  - {id: bottle_3_5, category: bottle, variant: wine, 'on': {object: shelf_3, level: 2, offset: [0.0, 0.0]}}
  - {id: bottle_3_6, category: bottle, variant: beer, 'on': {object: shelf_3, level: 2, offset: [0.5, 0.0]}}
  - {id: shelf_4, category: shelf, variant: bottle_rack, position: [11.8, 9.69], yaw: 180, group: shelf_set_4}
  - {id: bottle_4_1, category: bottle, variant: beer, 'on': {object: shelf_4, level: 1, offset: [-0.5, 0.0]}}
  - {id: bottle_4_2, category: bottle, variant: wine, 'on': {object: shelf_4, level: 1, offset: [0.0, 0.0]}}
  - {id: bottle_4_3, category: bottle, variant: beer, 'on': {object: shelf_4, level: 1, offset: [0.5, 0.0]}}
  - {id: bottle_4_4, category: bottle, variant: wine, 'on': {object: shelf_4, level: 2, offset: [-0.5, 0.0]}}
  - {id: bottle_4_5, category: bottle, variant: beer, 'on': {object: shelf_4, level: 2, offset: [0.0, 0.0]}}
  - {id: bottle_4_6, category: bottle, variant: wine, 'on': {object: shelf_4, level: 2, offset: [0.5, 0.0]}}
  - {id: table_1, category: table, variant: square, position: [2.5, 2.0], group: table_set_1}
  - {id: chair_1_1, category: chair, variant: ladder, position: [1.7, 2.0], yaw: 90, group: table_set_1}
  - {id: chair_1_2, category: chair, variant: ladder, position: [3.3, 2.0], yaw: 270, group: table_set_1}
  - {id: chair_1_3, category: chair, variant: ladder, position: [2.5, 1.2], yaw: 0, group: table_set_1}
  - {id: table_2, category: table, variant: round, position: [7.0, 2.0], group: table_set_2}
  - {id: chair_2_1, category: chair, variant: ladder, position: [6.15, 2.0], yaw: 90, group: table_set_2}
  - {id: chair_2_2, category: chair, variant: ladder, position: [7.85, 2.0], yaw: 270, group: table_set_2}
  - {id: chair_2_3, category: chair, variant: ladder, position: [7.0, 1.15], yaw: 0, group: table_set_2}
  - {id: table_3, category: table, variant: square, position: [11.5, 2.0], group: table_set_3}
  - {id: chair_3_1, category: chair, variant: ladder, position: [10.7, 2.0], yaw: 90, group: table_set_3}
  - {id: chair_3_2, category: chair, variant: ladder, position: [12.3, 2.0], yaw: 270, group: table_set_3}
  - {id: chair_3_3, category: chair, variant: ladder, position: [11.5, 1.2], yaw: 0, group: table_set_3}
  - {id: table_4, category: table, variant: round, position: [2.5, 4.5], group: table_set_4}
  - {id: chair_4_1, category: chair, variant: ladder, position: [1.65, 4.5], yaw: 90, group: table_set_4}
  - {id: chair_4_2, category: chair, variant: ladder, position: [3.35, 4.5], yaw: 270, group: table_set_4}
  - {id: chair_4_3, category: chair, variant: ladder, position: [2.5, 3.65], yaw: 0, group: table_set_4}
  - {id: table_5, category: table, variant: square, position: [7.0, 4.5], group: table_set_5}
  - {id: chair_5_1, category: chair, variant: ladder, position: [6.2, 4.5], yaw: 90, group: table_set_5}
  - {id: chair_5_2, category: chair, variant: ladder, position: [7.8, 4.5], yaw: 270, group: table_set_5}
  - {id: chair_5_3, category: chair, variant: ladder, position: [7.0, 3.7], yaw: 0, group: table_set_5}
  - {id: table_6, category: table, variant: round, position: [11.5, 4.5], group: table_set_6}
  - {id: chair_6_1, category: chair, variant: ladder, position: [10.65, 4.5], yaw: 90, group: table_set_6}
  - {id: chair_6_2, category: chair, variant: ladder, position: [12.35, 4.5], yaw: 270, group: table_set_6}
  - {id: chair_6_3, category: chair, variant: ladder, position: [11.5, 3.65], yaw: 0, group: table_set_6}
