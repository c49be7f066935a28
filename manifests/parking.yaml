# Manifest of parking: 5 targets. Frozen manifests are verified by checksum;
# edit only a draft, then `exploreai manifest freeze`.
format: exploreai-manifest/1
scene: parking
version: base
status: frozen
scene_sha256: 99f931a9a24a7742fc4ee0851812467e34650ed4638a15f11c956fe4661d13af
tolerance_m: 2.0
notes: 'Drafted from the oracle (visibility from walkable space connected to the spawn; orbit sides reachable). Reviewed 2026-12-14
  by one reviewer (no second annotator yet): 5 targets, as in the paper''s manifest; reachable views spot-checked. Object
  yaws added 2026-12-14 (views are scored by the bearing they were taken from); targets and views unchanged.'
checksum: sha256:9b077fcc2ecca158286d716d6fb6cbfcdc71e6b7a8fd4f5006f153e02296dff9
targets:
  - {"id": "sedan", "category": "car", "asset": "sedan", "position": [14.0, 0.0, 9.0], "size": [1.82, 1.38, 4.45], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 0.0}
  - {"id": "hatchback", "category": "car", "asset": "hatchback", "position": [22.0, 0.0, 21.0], "size": [1.76, 1.5, 3.75], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 180.0}
  - {"id": "box_truck", "category": "truck", "asset": "box", "position": [30.0, 0.0, 9.0], "size": [2.5, 3.25, 6.35], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 0.0}
  - {"id": "pickup", "category": "truck", "asset": "pickup", "position": [12.0, 0.0, 22.0], "size": [1.92, 1.9, 5.45], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 90.0}
  - {"id": "city_bus", "category": "bus", "asset": "city", "position": [26.0, 0.0, 15.0], "size": [2.52, 3.1, 11.025], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable", "yaw_deg": 90.0}
excluded: []
