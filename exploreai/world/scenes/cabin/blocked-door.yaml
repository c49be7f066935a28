# Regression fixture: crates block the doorway from the living room to the bedroom.
base: cabin
version: blocked-door
title: Cabin with the bedroom door blocked
changes:
  - block: {at: [3.0, 4.5], variant: crates}
