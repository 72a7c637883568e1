# Paper Fig. 3b: the removed piece is put back under the legs that wait over it.
defaults:
  - scaffold_schema
name: appearing_scaffold
restore_delay: 1.0
