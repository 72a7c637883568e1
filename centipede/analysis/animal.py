"""How far a run's gait is from *Scolopendra polymorpha*'s, from its recorded summary.

The animal search (``+experiment=animal_search``, docs/gait.md §5) minimises
`animal_distance`; `experiments.run` returns it as the task's value when
``objective=animal_distance`` (`OBJECTIVES`), and the reports recompute it from
summary.parquet with the same function, so the number Optuna saw is the number the
tables show.

The target (B. Chong et al., APS March Meeting 2020, abstract U22.3; S. polymorpha on a
treadmill, 5 trials): ≈ 2 spatial leg waves along the body, 0.41 ± 0.05 body lengths
per step cycle, waves retrograde (head to tail).

The distance of a gait that *could* be the animal's — the run ended "ok", it is
physically valid (`centipede.analysis.validity`), its waves are retrograde and it has
converged to an ordered wave (`centipede.analysis.order`: a disordered pattern's wave
number is not a wave number) — is the Euclidean norm of the two relative errors,

    D = √( ((W − 2) / 2)² + ((BLC − 0.41) / 0.41)² ),          dimensionless,

W the wave number from the neighbour lags (``wave_number_lags``, waves) and BLC the
stride over the body length (``speed_body_lengths_per_cycle``). Relative errors make a
100 % miss of either target cost the same; D is capped at `CAP` (W ≈ 8, the largest of
the Morris design, is D ≈ 3.2). Any other run — invalid, prograde, disordered, diverged
or without the two metrics — scores `INVALID_OFFSET` + its capped D (`CAP` if D is not
defined), so it is worse than every admissible gait while the invalid ones still rank
by how close they came (the sampler learns from them too).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

#: S. polymorpha's leg-wave number (spatial waves along the body; Chong et al. 2020).
TARGET_WAVES = 2.0
#: S. polymorpha's speed per step cycle (body lengths / cycle, treadmill; Chong et al.).
TARGET_BLC = 0.41
#: Largest distance an admissible gait scores (dimensionless; above every design point).
CAP = 4.0
#: Added to an inadmissible run's distance: CAP + 1 > CAP, so any invalid run is worse.
INVALID_OFFSET = CAP + 1.0


def _number(value: Any) -> float:
    """A finite float, or NaN for None, pandas' NA, text and infinities."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        return math.nan
    return x if math.isfinite(x) else math.nan


def _true(value: Any) -> bool:
    """True only for a recorded True (JSON's, or numpy's from summary.parquet); None,
    pandas' NA (not judged) and False are not."""
    return isinstance(value, bool | np.bool_) and bool(value)


def gait_distance(summary: Mapping[str, Any]) -> float:
    """D of the two relative errors (NaN when W or BLC is not recorded), uncapped."""
    w = _number(summary.get("wave_number_lags"))
    blc = _number(summary.get("speed_body_lengths_per_cycle"))
    return math.hypot((w - TARGET_WAVES) / TARGET_WAVES, (blc - TARGET_BLC) / TARGET_BLC)


def admissible(summary: Mapping[str, Any]) -> bool:
    """A gait that could be the animal's: ok, physically valid, retrograde, converged."""
    return (
        summary.get("status") == "ok"
        and _true(summary.get("physically_valid"))
        and summary.get("wave_direction") == "retrograde"
        and _true(summary.get("converged"))
    )


def animal_distance(summary: Mapping[str, Any]) -> float:
    """The search's objective (dimensionless, lower is closer): capped D for an
    admissible gait, in [0, CAP]; INVALID_OFFSET + capped D (or + CAP) otherwise."""
    d = gait_distance(summary)
    capped = CAP if math.isnan(d) else min(d, CAP)
    return capped if admissible(summary) and not math.isnan(d) else INVALID_OFFSET + capped


#: Composite objectives, by the name ``objective=`` takes, computed from a summary.
OBJECTIVES: dict[str, Callable[[Mapping[str, Any]], float]] = {
    "animal_distance": animal_distance,
}
