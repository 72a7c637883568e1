"""Order of the gait and its convergence: neighbour-lag coherence per cycle, against the
same statistic under random initial states (the null), not a smoothing window.

A travelling wave is a gait in which every neighbour pair (i, i+1) steps with the same
phase lag Δφ (`centipede.analysis.gait`): the wave number is (N − 1)·Δφ and the wave
keeps its shape. A disordered gait has lags that scatter around the circle. Body cycles
are consecutive windows of one step period T from the first sample on, T the median
period of all the run's step cycles (not only the analysis window's: on 1 mm rough
ground chattering legs make the window's median 0.12 s, a third of a real step, and
leave most cycles without lags). In body cycle k each pair with a step cycle (of its front leg)
starting in it has one lag Δφ_i (the circular mean if two start there); the **order
parameter** is their mean resultant length,

    R_k = |Σ_i exp(2πi·Δφ_i)| / m_k      (m_k pairs),

1 when every pair steps at one lag, ≈ 1/√m_k when the lags are independent. R_k is
undefined (NaN) when fewer than half the N − 1 pairs have a lag in the cycle (legs that
do not step: no wave to judge).

**The null** is R under the random initial state of MODEL.md §8 that Section 4 starts
from (`centipede.initial_state`): each leg in stance or swing with probability ½, the
feet uniform over the non-crossing configurations of the stroke. A state is read as
phases of the cycle, as if each leg moved through its stroke at a constant pace:
stance ψ = D·(x_AEP − x_L)/(x_AEP + x_PEP), swing ψ = D + (1 − D)·(x_L + x_PEP)/(x_AEP
+ x_PEP) (D the duty factor, 0.5 when the run has none), and the lag of pair i is
(ψ_i − ψ_i+1) mod 1 (leg i+1 touches down that much of a cycle after leg i).
`NULL_DRAWS` states are drawn from the run's seed; for a cycle with m_k < N − 1 pairs
the null takes a random m_k of each state's N − 1 lags. Without the non-crossing
constraint and at D = ½ these lags are independent and uniform and R follows the
Rayleigh distribution; the constraint correlates neighbours, and raises the 99 %
quantile at N = 20 from 0.48 (Rayleigh) to 0.54 at D = ½ and 0.57 at the flat gait's
D ≈ 0.30 (tested).

- a cycle is **ordered** when R_k exceeds the null's `ORDER_QUANTILE` (99 %) quantile
  for its m_k;
- the gait **converges** at the start of the first cycle that begins `CONFIRM_CYCLES` (3)
  consecutive ordered cycles: by chance, under the null, 1 % per cycle, 10⁻⁶ for three;
  a single lucky cycle is not convergence. The run counts as converged
  (``converged``) when that is by the start of the analysis window and at least
  `WINDOW_ORDERED_MIN` (half) of the window's cycles are ordered, so that its steady
  metrics describe an ordered gait (1 mm rough ground orders at 0 s, then keeps order
  in 10 % of the window's cycles);
- **persistence** after convergence: the fraction of the defined cycles from then on
  that are ordered, the number of lapses (maximal runs of cycles that are not), and the
  longest lapse (s). A transient excursion is a lapse, not a failure to converge. An
  undefined cycle (legs not stepping) inside that stretch is a lapse; undefined cycles
  at the end of the recording (whose lags it cuts) are left out;
- the **steady order time**: the start of the first cycle that begins `CONFIRM_CYCLES`
  consecutive cycles at or above the 5 % quantile of R over the analysis window (how
  long the approach to the steady order takes; the steady distribution, not a null).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from centipede.initial_state import sample_foot_positions_many

#: Upper quantile of the null above which a cycle counts as ordered.
ORDER_QUANTILE = 0.99
#: Random initial states drawn for the null: the 99 % quantile then has a standard
#: error of √(q(1−q)/n)/density ≈ 0.002 in R at m = 19.
NULL_DRAWS = 20000
#: Lower quantile of the steady R (analysis window) that the approach must reach.
STEADY_QUANTILE = 0.05
#: Consecutive ordered cycles that confirm convergence (chance under the null 1e-6).
CONFIRM_CYCLES = 3
#: Share of the analysis window's cycles that must be ordered for the run to count as
#: converged: more ordered than not (flat ground: all of them).
WINDOW_ORDERED_MIN = 0.5


@dataclass(frozen=True)
class CycleOrder:
    """Per body cycle (n_cycles,): ``start`` (s), ``order`` R_k (NaN: undefined),
    ``lags`` m_k (pairs with a lag), ``threshold`` (the null's quantile for m_k; NaN
    where undefined), ``ordered`` (bool). ``period`` (s) is the cycle length."""

    period: float
    start: np.ndarray
    order: np.ndarray
    lags: np.ndarray
    threshold: np.ndarray
    ordered: np.ndarray


@dataclass(frozen=True)
class StrokeGeometry:
    """What the null needs from the config: ``x_pep``, ``x_aep`` (m, the stroke),
    ``spacing`` (m, |r_T − r_C| + |r_C − r_T|) and ``duty`` (the duty factor)."""

    x_pep: float
    x_aep: float
    spacing: float
    duty: float


def initial_state_lags(
    rng: np.random.Generator, n_legs: int, geometry: StrokeGeometry, draws: int = NULL_DRAWS
) -> np.ndarray:
    """Neighbour lags (draws, n_legs − 1) in [0, 1) of random initial states read as
    phases (see the module)."""
    g = geometry
    stance = rng.integers(0, 2, size=(draws, n_legs)) == 0
    x = sample_foot_positions_many(rng, draws, n_legs, g.x_pep, g.x_aep, g.spacing)
    stroke = g.x_aep + g.x_pep
    psi = np.where(
        stance, g.duty * (g.x_aep - x) / stroke, g.duty + (1 - g.duty) * (x + g.x_pep) / stroke
    )
    return (psi[:, :-1] - psi[:, 1:]) % 1.0


def null_quantile(
    null_lags: np.ndarray, m: int, rng: np.random.Generator, q: float = ORDER_QUANTILE
) -> float:
    """Upper ``q`` quantile of R over ``m`` of each draw's lags (all of them when m is
    their number, else a random m per draw); ``null_lags`` (draws, pairs)."""
    lags = null_lags
    if m < null_lags.shape[1]:
        pick = np.argsort(rng.random(null_lags.shape), axis=1)[:, :m]
        lags = np.take_along_axis(null_lags, pick, axis=1)
    r = np.abs(np.exp(2j * np.pi * lags).mean(axis=1))
    return float(np.quantile(r, q))


def cycle_order(
    cycles: pd.DataFrame,
    n_legs: int,
    t_first: float,
    t_last: float,
    period: float,
    null_lags: np.ndarray,
    rng: np.random.Generator,
) -> CycleOrder:
    """R_k of the body cycles [t_first + kT, t_first + (k+1)T) that end by ``t_last``
    (s), from the step cycles of `centipede.analysis.gait.step_cycles` (all of the run),
    judged against ``null_lags`` (`initial_state_lags`; ``rng`` picks their subsets)."""
    start, order, m = cycle_resultants(cycles, n_legs, t_first, t_last, period)
    quantiles = {mm: null_quantile(null_lags, mm, rng) for mm in sorted(set(m[np.isfinite(order)]))}
    threshold = np.array([quantiles.get(mm, math.nan) for mm in m])
    threshold[~np.isfinite(order)] = math.nan
    ordered = np.isfinite(order) & (order > np.nan_to_num(threshold, nan=np.inf))
    return CycleOrder(period, start, order, m, threshold, ordered)


def cycle_resultants(
    cycles: pd.DataFrame, n_legs: int, t_first: float, t_last: float, period: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The body cycles of `cycle_order` without the null: their ``start`` (s), R_k (NaN:
    undefined) and m_k (pairs with a lag), each (n_cycles,); none when the period is
    undefined or there is no pair."""
    if not (np.isfinite(period) and period > 0) or n_legs < 2:
        return np.zeros(0), np.zeros(0), np.zeros(0, dtype=int)
    n_cycles = max(int(math.floor((t_last - t_first) / period + 1e-9)), 0)
    start = t_first + period * np.arange(n_cycles)
    valid = cycles.dropna(subset=["lag"])
    valid = valid[(valid["leg"] >= 1) & (valid["leg"] < n_legs)]
    k = np.floor((valid["t"].to_numpy(dtype=float) - t_first) / period + 1e-9).astype(int)
    pair = valid["leg"].to_numpy(dtype=np.int64) - 1
    z = np.exp(2j * np.pi * valid["lag"].to_numpy(dtype=float))
    keep = (k >= 0) & (k < n_cycles)
    per_pair = np.zeros((n_cycles, n_legs - 1), dtype=complex)
    np.add.at(per_pair, (k[keep], pair[keep]), z[keep])
    size = np.abs(per_pair)
    present = size > 1e-9  # a pair's circular mean (two opposite lags have none)
    unit = np.divide(per_pair, size, out=np.zeros_like(per_pair), where=present)
    m = present.sum(axis=1)
    order = np.divide(np.abs(unit.sum(axis=1)), m, out=np.full(n_cycles, np.nan), where=m > 0)
    order[m < max((n_legs - 1) / 2, 1)] = np.nan
    return start, order, m


def runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) index pairs of the maximal runs of True in ``mask``."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(np.int8), [0]])))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist(), strict=True))


def convergence_cycle(ordered: np.ndarray, confirm: int = CONFIRM_CYCLES) -> int | None:
    """Index of the first cycle that begins ``confirm`` consecutive ordered cycles."""
    for a, b in runs(ordered):
        if b - a >= confirm:
            return a
    return None


@dataclass(frozen=True)
class Persistence:
    """After convergence: ``fraction`` of defined cycles ordered, ``lapses`` (maximal
    runs of cycles not ordered), ``longest_lapse`` (s)."""

    fraction: float
    lapses: int
    longest_lapse: float


def persistence(order: CycleOrder, first: int) -> Persistence:
    """Persistence of the order from cycle ``first`` on (see the module)."""
    defined = np.isfinite(order.order[first:])
    last = int(np.flatnonzero(defined)[-1]) + 1 if defined.any() else 0
    ordered = order.ordered[first:][:last]  # the recording's end cuts the last lags
    defined = defined[:last]
    lapses = runs(~ordered)
    longest = max((b - a for a, b in lapses), default=0)
    fraction = float(ordered[defined].mean()) if defined.any() else math.nan
    return Persistence(fraction, len(lapses), longest * order.period)


def steady_order_cycle(order: CycleOrder, window_start: float) -> int | None:
    """First cycle beginning `CONFIRM_CYCLES` cycles with R at or above the lower
    `STEADY_QUANTILE` of the R of the cycles starting at or after ``window_start``."""
    late = order.order[(order.start >= window_start) & np.isfinite(order.order)]
    if late.size == 0:
        return None
    floor = float(np.quantile(late, STEADY_QUANTILE))
    return convergence_cycle(np.nan_to_num(order.order, nan=-1.0) >= floor)


def order_series(order: CycleOrder, t: np.ndarray) -> np.ndarray:
    """R_k of the cycle holding each sample time (n_samples,); NaN outside any cycle."""
    if order.start.size == 0:
        return np.full(t.size, np.nan)
    k = np.floor((t - order.start[0]) / order.period + 1e-9).astype(int)
    inside = (k >= 0) & (k < order.start.size)
    return np.where(inside, order.order[np.clip(k, 0, order.start.size - 1)], np.nan)
