"""Step cycles and inter-leg phase lags, from the recorded phase transitions.

Definitions (the "phase" definition of a step: it uses the controller's phase, not the
sensed contact):

- touchdown of leg i: a transition into stance (``events.to == 0``: rules A2, B2, C3);
- step cycle of leg i: from one touchdown to its next, of period T (s);
- phase lag of the neighbour pair (i, i+1) in that cycle:
  Δφ_i = ((t_td,i+1 − t_td,i) / T_i) mod 1, with t_td,i+1 the first touchdown of leg
  i+1 at or after t_td,i. Δφ in (0, ½) means leg i+1 steps after leg i: a retrograde
  wave (head to tail), as in centipedes;
- wave number: Σ_i ⟨Δφ_i⟩ over the N−1 neighbour pairs, ⟨·⟩ the mean over cycles.
"""

from __future__ import annotations

import numpy as np
import pandas as pd


def touchdown_times(events: pd.DataFrame, n_legs: int) -> list[np.ndarray]:
    """Sorted touchdown times (s) of legs 1 … n (list index = leg − 1)."""
    td = events[events["to"] == 0]
    return [np.sort(td.loc[td["leg"] == leg, "t"].to_numpy()) for leg in range(1, n_legs + 1)]


def step_cycles(events: pd.DataFrame, n_legs: int, t_from: float = 0.0,
                t_to: float = np.inf) -> pd.DataFrame:
    """One row per complete step cycle starting in [t_from, t_to): ``leg`` (1 = head),
    ``t`` (touchdown, s), ``period`` (s) and ``lag`` (Δφ to the leg behind; NaN for the
    last leg or when the leg behind never touches down in the cycle)."""
    td = touchdown_times(events, n_legs)
    rows = []
    for i in range(n_legs):
        times = td[i]
        behind = td[i + 1] if i + 1 < n_legs else np.array([])
        for t0, t1 in zip(times[:-1], times[1:]):
            if not (t_from <= t0 < t_to):
                continue
            period = t1 - t0
            j = np.searchsorted(behind, t0)
            lag = ((behind[j] - t0) / period) % 1.0 if j < behind.size else np.nan
            rows.append((i + 1, t0, period, lag))
    return pd.DataFrame(rows, columns=["leg", "t", "period", "lag"])


def wave_number_from_lags(cycles: pd.DataFrame, n_legs: int) -> float:
    """Σ over neighbour pairs of the mean lag; NaN if a pair has no cycle."""
    lags = cycles[cycles["leg"] < n_legs].groupby("leg")["lag"].mean()
    if len(lags) < n_legs - 1 or lags.isna().any():
        return float("nan")
    return float(lags.sum())
