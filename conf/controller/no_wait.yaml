# Ablation: the wait X of eq. (2) never holds; swinging legs always return at V_swing.
defaults:
  - controller_schema
name: no_wait
use_wait: false
