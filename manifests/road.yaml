# Manifest of road: 7 targets. Frozen manifests are verified by checksum;
# edit only a draft, then `exploreai manifest freeze`.
format: exploreai-manifest/1
scene: road
version: base
status: frozen
scene_sha256: 322c53117b2f135b39bf656c2f38b8fcd311567d4235a1205ec2cc5afe1264ed
tolerance_m: 2.0
notes: 'Drafted from the oracle (visibility from walkable space connected to the spawn; orbit sides reachable). Reviewed 2026-12-14
  by one reviewer (no second annotator yet): 7 targets, as in the paper''s manifest; reachable views spot-checked. Object
  yaws added 2026-12-14 (views are scored by the bearing they were taken from); targets and views unchanged.'
checksum: sha256:1cd5c1c18c239bed28edf42bef474cac2f3659f4ab8a7a6ccfbd550617ead73a
targets:
  - {"id": "parked_car", "category": "car", "asset": "sedan", "position": [16.0, 0.0, 8.4], "size": [1.82, 1.38, 4.45], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 90.0}
  - {"id": "traffic_light", "category": "traffic_light", "asset": "pole", "position": [24.0, 0.0, 6.2], "size": [0.36, 3.95, 0.39], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 0.0}
  - {"id": "stop_sign", "category": "street_sign", "asset": "stop", "position": [10.0, 0.0, 14.3], "size": [0.702, 2.451, 0.085], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 180.0}
  - {"id": "hydrant", "category": "hydrant", "asset": "classic", "position": [20.0, 0.0, 5.5], "size": [0.46, 0.78, 0.32], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 0.0}
  - {"id": "cone_1", "category": "traffic_cone", "asset": "tall", "position": [28.0, 0.0, 11.5], "size": [0.4, 0.74, 0.4], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 0.0}
  - {"id": "cone_2", "category": "traffic_cone", "asset": "short", "position": [30.0, 0.0, 11.0], "size": [0.44, 0.45, 0.44], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 0.0}
  - {"id": "bench", "category": "bench", "asset": "park", "position": [32.0, 0.0, 14.8], "size": [1.6, 0.9, 0.51], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 180.0}
excluded: []
