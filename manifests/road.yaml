# Manifest of road: 7 targets. Frozen manifests are verified by checksum;
# edit only a draft, then `exploreai manifest freeze`.
format: exploreai-manifest/1
scene: road
version: base
status: frozen
scene_sha256: 322c53117b2f135b39bf656c2f38b8fcd311567d4235a1205ec2cc5afe1264ed
tolerance_m: 2.0
notes: 'Drafted from the oracle (visibility from walkable space connected to the spawn; orbit sides reachable). Reviewed 2026-12-14
  by one reviewer (no second annotator yet): 7 targets, as in the paper''s manifest; reachable views spot-checked.'
checksum: sha256:b49cf4bd56ee6fcc4181d5ba38d0d40decc9a8a0b35a4023efd26907715c403e
targets:
  - {"id": "parked_car", "category": "car", "asset": "sedan", "position": [16.0, 0.0, 8.4], "size": [1.82, 1.38, 4.45], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable"}
  - {"id": "traffic_light", "category": "traffic_light", "asset": "pole", "position": [24.0, 0.0, 6.2], "size": [0.36, 3.95, 0.39], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable"}
  - {"id": "stop_sign", "category": "street_sign", "asset": "stop", "position": [10.0, 0.0, 14.3], "size": [0.702, 2.451, 0.085], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable"}
  - {"id": "hydrant", "category": "hydrant", "asset": "classic", "position": [20.0, 0.0, 5.5], "size": [0.46, 0.78, 0.32], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable"}
  - {"id": "cone_1", "category": "traffic_cone", "asset": "tall", "position": [28.0, 0.0, 11.5], "size": [0.4, 0.74, 0.4], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable"}
  - {"id": "cone_2", "category": "traffic_cone", "asset": "short", "position": [30.0, 0.0, 11.0], "size": [0.44, 0.45, 0.44], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable"}
  - {"id": "bench", "category": "bench", "asset": "park", "position": [32.0, 0.0, 14.8], "size": [1.6, 0.9, 0.51], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable"}
excluded: []
