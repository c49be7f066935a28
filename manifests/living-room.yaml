# Manifest of living-room: 10 targets. Frozen manifests are verified by checksum;
# edit only a draft, then `exploreai manifest freeze`.
format: exploreai-manifest/1
scene: living-room
version: base
status: frozen
scene_sha256: 53783f9cc2b21c84f228c96acff9ce84f0025fae1f993bec15fcdf2b64bbff46
tolerance_m: 0.75
notes: 'Drafted from the oracle (visibility from walkable space connected to the spawn; orbit sides reachable). Reviewed 2026-12-14
  by one reviewer (no second annotator yet): 10 targets, as in the paper''s manifest; reachable views spot-checked. Object
  yaws added 2026-12-14 (views are scored by the bearing they were taken from); targets and views unchanged.'
checksum: sha256:1d736ca37c8e4f18af51a35986008386dd9de324b0351df01af94369fb931b86
targets:
  - {"id": "tv_stand", "category": "cabinet", "asset": "low", "position": [3.5, 0.0, 5.6], "size": [1.4, 0.85, 0.475], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "yaw_deg": 180.0}
  - {"id": "tv", "category": "tv", "asset": "flat", "position": [3.5, 0.85, 5.6], "size": [1.1, 0.76, 0.22], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "yaw_deg": 180.0}
  - {"id": "sofa", "category": "sofa", "asset": "classic", "position": [3.5, 0.0, 2.2], "size": [2.0, 0.87, 0.86], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 0.0}
  - {"id": "coffee_table", "category": "table", "asset": "round", "position": [3.5, 0.0, 3.8], "size": [1.0, 0.76, 1.0], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "yaw_deg": 0.0}
  - {"id": "armchair_west", "category": "chair", "asset": "armchair", "position": [1.4, 0.0, 3.8], "size": [0.6, 0.92, 0.58], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 90.0}
  - {"id": "armchair_east", "category": "chair", "asset": "armchair", "position": [5.6, 0.0, 3.8], "size": [0.6, 0.92, 0.58], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 270.0}
  - {"id": "bookcase", "category": "shelf", "asset": "bookcase", "position": [0.3, 0.0, 1.6], "size": [1.0, 1.9, 0.36], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "yaw_deg": 90.0}
  - {"id": "floor_lamp", "category": "lamp", "asset": "floor", "position": [6.4, 0.0, 5.4], "size": [0.44, 1.65, 0.44], "views": ["back", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: front, right not reachable", "yaw_deg": 0.0}
  - {"id": "plant", "category": "plant", "asset": "potted", "position": [0.6, 0.0, 5.4], "size": [0.61, 1.18, 0.6], "views": ["right", "back"], "required": 2, "reason": "wall-adjacent or hemmed in: front, left not reachable", "yaw_deg": 0.0}
  - {"id": "painting", "category": "picture_frame", "asset": "landscape", "position": [6.9, 1.3, 2.4], "size": [0.9, 0.6, 0.045], "views": ["front", "right", "left"], "required": 2, "reason": "wall-adjacent or hemmed in: back not reachable", "yaw_deg": 270.0}
excluded: []
