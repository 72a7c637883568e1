# The paper's reflex law with Table 1's constants (centipede/config.py, ControllerConfig).
defaults:
  - controller_schema
name: reflex
