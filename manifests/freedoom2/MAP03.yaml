# Manifest of freedoom2/MAP03: 19 targets. Frozen manifests are verified by checksum;
# edit only a draft, then `exploreai manifest freeze`.
format: exploreai-manifest/1
scene: freedoom2/MAP03
version: base
status: frozen
scene_sha256: a8772e088847032510d97ba2312406a6998f21cbab44d4ff10696faa9c0ecd4b
tolerance_m: 0.75
notes: 'Drafted 2026-12-17 from the map''s things and a walk over a 1 m grid (139 cells reached from the spawn at 7.0, 37.0).
  Reviewed 2026-12-17 by one reviewer: every target was seen in the label buffer from a walkable cell while drafting; the
  class-to-category table checked against the map''s things; MAP01''s walkable region compared with a tester''s learned map
  (same extent). Doors, lifts and switches are not used: only what the spawn''s region offers.'
checksum: sha256:b24cb11e40a13bc062716164c22d30c3696ec661e5e39f2c6c7ea82558fbc9e7
targets:
  - {"id": "armorbonus_5", "category": "armour", "asset": "ArmorBonus", "position": [3.5, 0.375, 29.5], "size": [0.406, 0.594, 0.406], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "armorbonus_6", "category": "armour", "asset": "ArmorBonus", "position": [3.5, 0.375, 30.5], "size": [0.406, 0.594, 0.406], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "armorbonus_7", "category": "armour", "asset": "ArmorBonus", "position": [3.5, 0.375, 31.5], "size": [0.406, 0.594, 0.406], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "armorbonus_8", "category": "armour", "asset": "ArmorBonus", "position": [3.5, 0.375, 32.5], "size": [0.406, 0.594, 0.406], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "armorbonus_9", "category": "armour", "asset": "ArmorBonus", "position": [16.5, 0.0, 35.5], "size": [0.406, 0.594, 0.406], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "armorbonus_10", "category": "armour", "asset": "ArmorBonus", "position": [16.5, 0.0, 36.5], "size": [0.406, 0.594, 0.406], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "armorbonus_11", "category": "armour", "asset": "ArmorBonus", "position": [16.5, 0.0, 37.5], "size": [0.406, 0.594, 0.406], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "armorbonus_12", "category": "armour", "asset": "ArmorBonus", "position": [16.5, 0.0, 38.5], "size": [0.406, 0.594, 0.406], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "healthbonus_5", "category": "health", "asset": "HealthBonus", "position": [3.5, 0.0, 35.5], "size": [0.344, 0.469, 0.344], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "healthbonus_6", "category": "health", "asset": "HealthBonus", "position": [3.5, 0.0, 36.5], "size": [0.344, 0.469, 0.344], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "healthbonus_7", "category": "health", "asset": "HealthBonus", "position": [3.5, 0.0, 37.5], "size": [0.344, 0.469, 0.344], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "healthbonus_8", "category": "health", "asset": "HealthBonus", "position": [3.5, 0.0, 38.5], "size": [0.344, 0.469, 0.344], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "healthbonus_9", "category": "health", "asset": "HealthBonus", "position": [16.5, 0.375, 29.5], "size": [0.344, 0.469, 0.344], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "healthbonus_10", "category": "health", "asset": "HealthBonus", "position": [16.5, 0.375, 30.5], "size": [0.344, 0.469, 0.344], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "healthbonus_11", "category": "health", "asset": "HealthBonus", "position": [16.5, 0.375, 31.5], "size": [0.344, 0.469, 0.344], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "healthbonus_12", "category": "health", "asset": "HealthBonus", "position": [16.5, 0.375, 32.5], "size": [0.344, 0.469, 0.344], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.5 m away; a sprite: no sides"}
  - {"id": "shotgun_1", "category": "weapon", "asset": "Shotgun", "position": [10.0, 0.0, 34.0], "size": [1.188, 0.406, 1.188], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.8 m away; a sprite: no sides"}
  - {"id": "techpillar_1", "category": "column", "asset": "TechPillar", "position": [5.0, 0.0, 34.0], "size": [0.812, 4.0, 0.812], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.8 m away; a sprite: no sides"}
  - {"id": "techpillar_2", "category": "column", "asset": "TechPillar", "position": [15.0, 0.0, 34.0], "size": [0.812, 4.0, 0.812], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.8 m away; a sprite: no sides"}
excluded:
  - {"id": "allmap_1", "category": "powerup", "reason": "not reachable by walking from the spawn (nearest walkable cell 128.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_1", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 23.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_2", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 22.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_3", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 44.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_4", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 43.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_13", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 82.7 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_14", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 81.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_15", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 84.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_16", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 82.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "backpack_1", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 37.9 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "bluecard_1", "category": "key", "reason": "not reachable by walking from the spawn (nearest walkable cell 52.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "chaingun_1", "category": "weapon", "reason": "not reachable by walking from the spawn (nearest walkable cell 42.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "chainsaw_1", "category": "weapon", "reason": "not reachable by walking from the spawn (nearest walkable cell 68.6 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "clipbox_1", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 51.9 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "clipbox_2", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 66.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "clipbox_3", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 105.2 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "deadmarine_1", "category": "remains", "reason": "DeadMarine: remains are not documented (flat remains on the floor, or gore)"}
  - {"id": "deadmarine_2", "category": "remains", "reason": "DeadMarine: remains are not documented (flat remains on the floor, or gore)"}
  - {"id": "deadmarine_3", "category": "remains", "reason": "DeadMarine: remains are not documented (flat remains on the floor, or gore)"}
  - {"id": "deadzombieman_1", "category": "remains", "reason": "DeadZombieMan: remains are not documented (flat remains on the floor, or gore)"}
  - {"id": "greenarmor_1", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 52.2 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "healthbonus_1", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 24.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "healthbonus_2", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 23.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "healthbonus_3", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 38.2 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "healthbonus_4", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 37.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "medikit_1", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 52.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "medikit_2", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 106.2 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "redcard_1", "category": "key", "reason": "not reachable by walking from the spawn (nearest walkable cell 17.6 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "rocketlauncher_1", "category": "weapon", "reason": "not reachable by walking from the spawn (nearest walkable cell 60.2 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shell_1", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 39.6 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shell_2", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 37.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shell_3", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 51.7 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shell_4", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 14.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shell_5", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 48.4 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shell_6", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 5.7 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shell_7", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 14.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shellbox_1", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 51.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shellbox_2", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 107.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_1", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 44.9 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_2", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 39.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_3", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 52.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_4", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 52.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_5", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 52.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_6", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 41.9 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_7", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 52.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_8", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 63.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_9", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 69.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_10", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 60.9 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "techlamp_1", "category": "light", "reason": "not reachable by walking from the spawn (nearest walkable cell 44.7 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "techlamp_2", "category": "light", "reason": "not reachable by walking from the spawn (nearest walkable cell 107.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "techlamp2_1", "category": "light", "reason": "not reachable by walking from the spawn (nearest walkable cell 30.4 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "techlamp2_2", "category": "light", "reason": "not reachable by walking from the spawn (nearest walkable cell 28.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "techlamp2_3", "category": "light", "reason": "not reachable by walking from the spawn (nearest walkable cell 29.7 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "techlamp2_4", "category": "light", "reason": "not reachable by walking from the spawn (nearest walkable cell 33.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "techpillar_3", "category": "column", "reason": "not reachable by walking from the spawn (nearest walkable cell 125.2 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "techpillar_4", "category": "column", "reason": "not reachable by walking from the spawn (nearest walkable cell 118.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "techpillar_5", "category": "column", "reason": "not reachable by walking from the spawn (nearest walkable cell 139.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "techpillar_6", "category": "column", "reason": "not reachable by walking from the spawn (nearest walkable cell 133.2 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "yellowcard_1", "category": "key", "reason": "not reachable by walking from the spawn (nearest walkable cell 59.6 m away: behind a door, a lift or a switch, or on a ledge)"}
