# Three 1 mm blocks, 8 mm long, 16 mm apart (terrains/config.py, BumpsConfig).
defaults:
  - bumps_schema
name: bumps
kind: blocks
