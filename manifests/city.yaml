# Manifest of city: 9 targets. Frozen manifests are verified by checksum;
# edit only a draft, then `exploreai manifest freeze`.
format: exploreai-manifest/1
scene: city
version: base
status: frozen
scene_sha256: 57955f0f9e81a76f80d8371aae03ae01206c4dcfdfd3198ee0590fabb4b5e2bc
tolerance_m: 2.0
notes: 'Drafted from the oracle (visibility from walkable space connected to the spawn; orbit sides reachable). Reviewed 2026-12-14
  by one reviewer (no second annotator yet): 9 targets, as in the paper''s manifest; reachable views spot-checked. Object
  yaws added 2026-12-14 (views are scored by the bearing they were taken from); targets and views unchanged.'
checksum: sha256:8ddb2fb4c411064cde61357be2d8d6d8b78fb066c827a65c286a1ecfbc5ff6dc
targets:
  - {"id": "office_block", "category": "building", "asset": "block", "position": [12.0, 0.0, 34.0], "size": [8.4, 10.4, 8.4], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 180.0}
  - {"id": "tower", "category": "building", "asset": "tower", "position": [30.0, 0.0, 34.0], "size": [6.0, 19.0, 6.05], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 180.0}
  - {"id": "house", "category": "building", "asset": "house", "position": [40.0, 0.0, 8.0], "size": [8.4, 7.0, 7.4], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 0.0}
  - {"id": "oak", "category": "tree", "asset": "round", "position": [20.0, 0.0, 26.5], "size": [2.47, 4.4, 2.281], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 0.0}
  - {"id": "pine", "category": "tree", "asset": "conifer", "position": [22.0, 0.0, 9.0], "size": [2.6, 4.6, 2.535], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 0.0}
  - {"id": "plaza_bench", "category": "bench", "asset": "stone", "position": [26.0, 0.0, 26.8], "size": [1.8, 0.5, 0.55], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 180.0}
  - {"id": "hydrant", "category": "hydrant", "asset": "pillar", "position": [15.0, 0.0, 16.2], "size": [0.26, 0.978, 0.38], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 0.0}
  - {"id": "info_sign", "category": "street_sign", "asset": "info", "position": [33.0, 0.0, 16.3], "size": [1.0, 2.3, 0.105], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 0.0}
  - {"id": "parked_hatchback", "category": "car", "asset": "hatchback", "position": [8.0, 0.0, 10.0], "size": [1.76, 1.5, 3.75], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 30.0}
excluded: []
