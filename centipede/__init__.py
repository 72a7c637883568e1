"""Terrain-adaptation experiments with a centipede-like robot under a reflex controller."""

import os

# Arrow's default memory pool (mimalloc) keeps what it frees for reuse: a 20 s run at 20
# legs, whose tables are written and then read back for the summary and the metrics,
# peaked at 230 MB of resident memory with it and at 209 MB with the system allocator,
# which returns freed blocks (2026-12-16, benchmarks/README.md). The tables are a few MB,
# so the pool's speed does not matter. Arrow reads this when it first allocates; a user's
# own choice (the variable already set) wins.
os.environ.setdefault("ARROW_DEFAULT_MEMORY_POOL", "system")
