# Ablation: no C rules; no leg follows the contact point of the leg in front.
defaults:
  - controller_schema
name: no_following
use_following: false
