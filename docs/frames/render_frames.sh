#!/usr/bin/env bash
# Re-render the frames shown in the README and docs (run from the repo root after `make setup`).
set -euo pipefail
py=.venv/bin/python
out=docs/frames
while read -r scene pose pitch name; do
  "$py" -m exploreai render "$scene" --pose "$pose" --pitch "$pitch" --out "$out/$name.png" >/dev/null
done <<'POSES'
bar 4.75,0.6,20 -8 bar_hall
bar 7.0,5.2,0 -10 bar_counter
cabin 3.5,2.5,0 0 cabin_living
cabin 8.0,1.2,30 -10 cabin_kitchen
living-room 3.5,0.8,0 -5 living-room_front
living-room 5.8,1.2,300 -10 living-room_corner
road 6,10,90 0 road_street
road 22,9,60 0 road_corner
city 6,21,90 5 city_avenue
city 24,20,20 10 city_plaza
parking 4,15,90 0 parking_lot
parking 20,4,30 0 parking_trucks
POSES
echo "frames in $out"
