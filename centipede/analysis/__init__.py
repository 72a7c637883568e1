"""Analysis of recorded runs: pure functions over the tables of a run directory."""
