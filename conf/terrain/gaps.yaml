# Static holes in the ground (terrains/config.py, GapsConfig).
defaults:
  - gaps_schema
name: gaps
