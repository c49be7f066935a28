# Manifest of freedoom2/MAP01: 6 targets. Frozen manifests are verified by checksum;
# edit only a draft, then `exploreai manifest freeze`.
format: exploreai-manifest/1
scene: freedoom2/MAP01
version: base
status: frozen
scene_sha256: a8772e088847032510d97ba2312406a6998f21cbab44d4ff10696faa9c0ecd4b
tolerance_m: 0.75
notes: 'Drafted 2026-12-17 from the map''s things and a walk over a 1 m grid (256 cells reached from the spawn at -6.0, -6.0).
  Reviewed 2026-12-17 by one reviewer: every target was seen in the label buffer from a walkable cell while drafting; the
  class-to-category table checked against the map''s things; MAP01''s walkable region compared with a tester''s learned map
  (same extent). Doors, lifts and switches are not used: only what the spawn''s region offers.'
checksum: sha256:6d001b45a7c45813ab049e31cc1ae01a4d966b93c81528323a441425ebcfe81a
targets:
  - {"id": "healthbonus_1", "category": "health", "asset": "HealthBonus", "position": [7.75, -1.0, 3.5], "size": [0.344, 0.469, 0.344], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.3 m away; a sprite: no sides"}
  - {"id": "healthbonus_2", "category": "health", "asset": "HealthBonus", "position": [7.75, -1.0, 5.5], "size": [0.344, 0.469, 0.344], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.3 m away; a sprite: no sides"}
  - {"id": "healthbonus_3", "category": "health", "asset": "HealthBonus", "position": [14.25, -1.0, 3.5], "size": [0.344, 0.469, 0.344], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.3 m away; a sprite: no sides"}
  - {"id": "healthbonus_4", "category": "health", "asset": "HealthBonus", "position": [14.25, -1.0, 5.5], "size": [0.344, 0.469, 0.344], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.3 m away; a sprite: no sides"}
  - {"id": "stimpack_2", "category": "health", "asset": "Stimpack", "position": [-5.0, 0.0, 0.0], "size": [0.594, 0.312, 0.594], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.8 m away; a sprite: no sides"}
  - {"id": "stimpack_3", "category": "health", "asset": "Stimpack", "position": [-3.0, 0.0, 0.0], "size": [0.594, 0.312, 0.594], "views": ["any"], "required": 1, "reason": "reachable: in view from a walkable cell 2.8 m away; a sprite: no sides"}
excluded:
  - {"id": "armorbonus_1", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 27.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_2", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 26.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_3", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 25.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_4", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 23.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_5", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 22.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_6", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 21.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_7", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 25.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_8", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 26.4 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_9", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 9.6 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_10", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 9.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_11", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 9.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_12", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 9.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_13", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 27.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_14", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 16.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_15", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 16.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_16", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 16.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_17", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 16.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_18", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 47.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_19", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 46.4 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "armorbonus_20", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 45.9 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "bigtree_1", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 22.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "bigtree_2", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 22.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "bigtree_3", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 41.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "bigtree_4", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 25.4 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "bigtree_5", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 44.4 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "bigtree_6", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 40.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "bigtree_7", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 40.7 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "bigtree_8", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 35.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "bigtree_9", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 42.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "bluearmor_1", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 32.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "chainsaw_1", "category": "weapon", "reason": "not reachable by walking from the spawn (nearest walkable cell 32.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "clip_1", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 19.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "clip_2", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 17.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "clip_3", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 5.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "clip_4", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 29.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "clip_5", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 38.7 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "column_1", "category": "column", "reason": "not reachable by walking from the spawn (nearest walkable cell 6.4 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "column_2", "category": "column", "reason": "not reachable by walking from the spawn (nearest walkable cell 26.9 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "column_3", "category": "column", "reason": "not reachable by walking from the spawn (nearest walkable cell 40.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "deadmarine_1", "category": "remains", "reason": "DeadMarine: remains are not documented (flat remains on the floor, or gore)"}
  - {"id": "explosivebarrel_1", "category": "barrel", "reason": "not reachable by walking from the spawn (nearest walkable cell 13.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "explosivebarrel_2", "category": "barrel", "reason": "not reachable by walking from the spawn (nearest walkable cell 8.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "explosivebarrel_3", "category": "barrel", "reason": "not reachable by walking from the spawn (nearest walkable cell 7.6 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "explosivebarrel_4", "category": "barrel", "reason": "not reachable by walking from the spawn (nearest walkable cell 8.4 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "explosivebarrel_5", "category": "barrel", "reason": "not reachable by walking from the spawn (nearest walkable cell 17.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "explosivebarrel_6", "category": "barrel", "reason": "not reachable by walking from the spawn (nearest walkable cell 18.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "greenarmor_1", "category": "armour", "reason": "not reachable by walking from the spawn (nearest walkable cell 19.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "healthbonus_5", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 21.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "healthbonus_6", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 20.6 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "healthbonus_7", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 22.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "healthbonus_8", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 22.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "healthbonus_9", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 42.7 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "healthbonus_10", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 44.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "healthbonus_11", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 45.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "medikit_1", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 13.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shell_1", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 29.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shell_2", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 25.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shell_3", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 34.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shell_4", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 47.4 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shell_5", "category": "ammunition", "reason": "not reachable by walking from the spawn (nearest walkable cell 44.2 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "shotgun_1", "category": "weapon", "reason": "not reachable by walking from the spawn (nearest walkable cell 27.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "soulsphere_1", "category": "powerup", "reason": "not reachable by walking from the spawn (nearest walkable cell 30.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stalagtite_1", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 34.5 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stalagtite_2", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 31.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stalagtite_3", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 41.6 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stalagtite_4", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 44.7 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stalagtite_5", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 44.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stalagtite_6", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 45.9 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stalagtite_7", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 48.4 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stalagtite_8", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 43.2 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stalagtite_9", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 48.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_1", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 24.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_4", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 19.7 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_5", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 39.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "stimpack_6", "category": "health", "reason": "not reachable by walking from the spawn (nearest walkable cell 44.2 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "techpillar_1", "category": "column", "reason": "not reachable by walking from the spawn (nearest walkable cell 40.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_1", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 21.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_2", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 25.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_3", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 28.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_4", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 20.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_5", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 26.7 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_6", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 39.9 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_7", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 43.7 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_8", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 41.4 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_9", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 41.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_10", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 39.3 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_11", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 33.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_12", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 43.2 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_13", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 43.1 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_14", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 36.6 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_15", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 42.2 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_16", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 47.0 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_17", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 46.8 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_18", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 50.9 m away: behind a door, a lift or a switch, or on a ledge)"}
  - {"id": "torchtree_19", "category": "tree", "reason": "not reachable by walking from the spawn (nearest walkable cell 50.4 m away: behind a door, a lift or a switch, or on a ledge)"}
