# Regression fixture: one stool at the counter is gone.
base: bar
version: missing-stool
title: Bar with a stool removed
changes:
  - remove: stool_3
