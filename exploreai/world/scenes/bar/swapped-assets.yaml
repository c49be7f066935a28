# Regression fixture: same categories, different assets (observable as a wrong-object change).
base: bar
version: swapped-assets
title: Bar with swapped chair and bottle assets
changes:
  - swap: {object: chair_2_1, variant: armchair}
  - swap: {object: bottle_3_2, variant: wine}
  - swap: {object: table_4, variant: square}
