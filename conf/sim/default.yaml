# Time steps, recording, engine settings (centipede/config.py, SimConfig).
defaults:
  - sim_schema
