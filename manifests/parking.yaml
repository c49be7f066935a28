# Manifest of parking: 5 targets. Frozen manifests are verified by checksum;
# edit only a draft, then `exploreai manifest freeze`.
format: exploreai-manifest/1
scene: parking
version: base
status: frozen
scene_sha256: 99f931a9a24a7742fc4ee0851812467e34650ed4638a15f11c956fe4661d13af
tolerance_m: 2.0
notes: 'Drafted from the oracle (visibility from walkable space connected to the spawn; orbit sides reachable). Reviewed 2026-12-14
  by one reviewer (no second annotator yet): 5 targets, as in the paper''s manifest; reachable views spot-checked.'
checksum: sha256:1cf88774d871fde8ff94f2e0d6eed4638d3b8dc97c8cc49b3626acff210fe127
targets:
  - {"id": "sedan", "category": "car", "asset": "sedan", "position": [14.0, 0.0, 9.0], "size": [1.82, 1.38, 4.45], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable"}
  - {"id": "hatchback", "category": "car", "asset": "hatchback", "position": [22.0, 0.0, 21.0], "size": [1.76, 1.5, 3.75], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable"}
  - {"id": "box_truck", "category": "truck", "asset": "box", "position": [30.0, 0.0, 9.0], "size": [2.5, 3.25, 6.35], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable"}
  - {"id": "pickup", "category": "truck", "asset": "pickup", "position": [12.0, 0.0, 22.0], "size": [1.92, 1.9, 5.45], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable"}
  - {"id": "city_bus", "category": "bus", "asset": "city", "position": [26.0, 0.0, 15.0], "size": [2.52, 3.1, 11.025], "views": ["front", "right", "back", "left"], "required": 4, "reason": "free-standing: all four sides reachable"}
excluded: []
