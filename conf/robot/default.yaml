# Defaults and their reasons: centipede/config.py (RobotConfig). Values SI.
defaults:
  - robot_schema
