# Level ground (terrains/config.py, TerrainConfig).
defaults:
  - flat_schema
