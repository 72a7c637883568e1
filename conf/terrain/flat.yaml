# Level ground (centipede/config.py, TerrainConfig).
defaults:
  - terrain_schema
name: flat
