# Manifest of cabin: 31 targets. Frozen manifests are verified by checksum;
# edit only a draft, then `exploreai manifest freeze`.
format: exploreai-manifest/1
scene: cabin
version: base
status: frozen
scene_sha256: 876e1d5a4bd024b64173612d1a95b00fc5901b79ab06ab7052e46d918cdf5ccb
tolerance_m: 0.75
notes: 'Drafted from the oracle (visibility from walkable space connected to the spawn; orbit sides reachable). Reviewed 2026-12-14
  by one reviewer (no second annotator yet): 31 targets, as in the paper''s manifest; reachable views spot-checked. One edit:
  wardrobe back view removed (a sliver seen through the study door), required 4 -> 2. Object yaws added 2026-12-14 (views
  are scored by the bearing they were taken from); targets and views unchanged.'
checksum: sha256:e85ca2e6342a621cb402895808fcad7eaa32804f1b0b7d8af566637479ed1fab
targets:
  - {"id": "sofa", "category": "sofa", "asset": "sectional", "position": [2.0, 0.0, 0.6], "size": [2.3, 0.82, 1.7], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "group": "living_set", "yaw_deg": 0.0}
  - {"id": "armchair", "category": "chair", "asset": "armchair", "position": [5.0, 0.0, 1.0], "size": [0.6, 0.92, 0.58], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "group": "living_set", "yaw_deg": 315.0}
  - {"id": "coffee_table", "category": "table", "asset": "round", "position": [2.4, 0.0, 2.6], "size": [1.0, 0.76, 1.0], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "group": "living_set", "yaw_deg": 0.0}
  - {"id": "tv_stand", "category": "cabinet", "asset": "low", "position": [5.0, 0.0, 4.6], "size": [1.4, 0.85, 0.475], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "yaw_deg": 180.0}
  - {"id": "tv", "category": "tv", "asset": "flat", "position": [5.0, 0.85, 4.6], "size": [1.1, 0.76, 0.22], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "yaw_deg": 180.0}
  - {"id": "floor_lamp", "category": "lamp", "asset": "floor", "position": [0.4, 0.0, 4.55], "size": [0.44, 1.65, 0.44], "views": ["right", "back"], "required": 2, "reason": "wall-adjacent or hemmed in: front, left not reachable", "yaw_deg": 0.0}
  - {"id": "plant_living", "category": "plant", "asset": "potted", "position": [6.45, 0.0, 4.45], "size": [0.61, 1.18, 0.6], "views": ["back", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: front, right not reachable", "yaw_deg": 0.0}
  - {"id": "bookcase", "category": "shelf", "asset": "bookcase", "position": [0.3, 0.0, 2.6], "size": [1.0, 1.9, 0.36], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "yaw_deg": 90.0}
  - {"id": "painting_living", "category": "picture_frame", "asset": "landscape", "position": [6.9, 1.3, 3.8], "size": [0.9, 0.6, 0.045], "views": ["front", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: right, back not reachable", "yaw_deg": 270.0}
  - {"id": "painting_sofa", "category": "picture_frame", "asset": "portrait", "position": [4.6, 1.2, 0.1], "size": [0.5, 0.75, 0.055], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "yaw_deg": 0.0}
  - {"id": "dining_table", "category": "table", "asset": "square", "position": [9.5, 0.0, 2.5], "size": [0.96, 0.76, 0.96], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "group": "dining_set", "yaw_deg": 0.0}
  - {"id": "chair_k1", "category": "chair", "asset": "ladder", "position": [8.7, 0.0, 2.5], "size": [0.46, 1.0, 0.46], "views": ["right", "back", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: front not reachable", "group": "dining_set", "yaw_deg": 90.0}
  - {"id": "chair_k2", "category": "chair", "asset": "ladder", "position": [10.3, 0.0, 2.5], "size": [0.46, 1.0, 0.46], "views": ["right", "back", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: front not reachable", "group": "dining_set", "yaw_deg": 270.0}
  - {"id": "chair_k3", "category": "chair", "asset": "ladder", "position": [9.5, 0.0, 1.7], "size": [0.46, 1.0, 0.46], "views": ["right", "back", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: front not reachable", "group": "dining_set", "yaw_deg": 0.0}
  - {"id": "chair_k4", "category": "chair", "asset": "ladder", "position": [9.5, 0.0, 3.3], "size": [0.46, 1.0, 0.46], "views": ["right", "back", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: front not reachable", "group": "dining_set", "yaw_deg": 180.0}
  - {"id": "pantry", "category": "cabinet", "asset": "tall", "position": [11.65, 0.0, 4.2], "size": [0.9, 1.8, 0.535], "views": ["front", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: right, back not reachable", "yaw_deg": 270.0}
  - {"id": "sideboard", "category": "cabinet", "asset": "low", "position": [9.5, 0.0, 0.32], "size": [1.4, 0.85, 0.475], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "yaw_deg": 0.0}
  - {"id": "plant_kitchen", "category": "plant", "asset": "tall", "position": [11.55, 0.0, 0.45], "size": [0.54, 1.5, 0.468], "views": ["front", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: right, back not reachable", "yaw_deg": 0.0}
  - {"id": "wine_bottle", "category": "bottle", "asset": "wine", "position": [9.7, 0.76, 2.6], "size": [0.078, 0.32, 0.078], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "group": "dining_set", "yaw_deg": 0.0}
  - {"id": "water_glass", "category": "glass", "asset": "tumbler", "position": [9.3, 0.76, 2.35], "size": [0.084, 0.12, 0.084], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "group": "dining_set", "yaw_deg": 0.0}
  - {"id": "bed", "category": "bed", "asset": "double", "position": [1.2, 0.0, 7.4], "size": [1.6, 1.0, 2.085], "views": ["front", "right"], "required": 2, "reason": "wall-adjacent or hemmed in: back, left not reachable", "yaw_deg": 90.0}
  - {"id": "nightstand", "category": "cabinet", "asset": "low", "position": [3.3, 0.0, 8.65], "size": [1.4, 0.85, 0.475], "views": ["front", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: right, back not reachable", "yaw_deg": 180.0}
  - {"id": "bedside_lamp", "category": "lamp", "asset": "desk", "position": [2.9, 0.85, 8.65], "size": [0.4, 0.64, 0.4], "views": ["front", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: right, back not reachable", "yaw_deg": 180.0}
  - {"id": "wardrobe", "category": "cabinet", "asset": "tall", "position": [5.6, 0.0, 6.3], "size": [0.9, 1.8, 0.535], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent: back against the bedroom/study wall (review: the draft counted a sliver seen through the study door as the back view)", "yaw_deg": 270.0}
  - {"id": "painting_bed", "category": "picture_frame", "asset": "portrait", "position": [0.1, 1.3, 6.1], "size": [0.5, 0.75, 0.055], "views": ["front", "right"], "required": 2, "reason": "wall-adjacent or hemmed in: back, left not reachable", "yaw_deg": 90.0}
  - {"id": "reading_chair", "category": "chair", "asset": "armchair", "position": [4.6, 0.0, 8.2], "size": [0.6, 0.92, 0.58], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "yaw_deg": 200.0}
  - {"id": "study_bookcase", "category": "shelf", "asset": "bookcase", "position": [11.7, 0.0, 7.0], "size": [1.0, 1.9, 0.36], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "yaw_deg": 270.0}
  - {"id": "desk", "category": "table", "asset": "square", "position": [8.5, 0.0, 8.3], "size": [0.96, 0.76, 0.96], "views": ["right", "back", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: front not reachable", "yaw_deg": 0.0}
  - {"id": "desk_chair", "category": "chair", "asset": "ladder", "position": [8.5, 0.0, 7.5], "size": [0.46, 1.0, 0.46], "views": ["right", "back", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: front not reachable", "yaw_deg": 0.0}
  - {"id": "old_tv", "category": "tv", "asset": "crt", "position": [8.5, 0.76, 8.4], "size": [0.6, 0.48, 0.755], "views": ["right", "back", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: front not reachable", "yaw_deg": 0.0}
  - {"id": "stool_study", "category": "stool", "asset": "square", "position": [10.6, 0.0, 8.55], "size": [0.4, 0.77, 0.4], "views": ["right", "back", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: front not reachable", "yaw_deg": 0.0}
excluded: []
