"""The gait before, on and after an obstacle, against flat ground's own fluctuation.

Windows, from the recorded files of the obstacle run (issue 12, item 4b):

- the **obstacle** is the span of the pieces of ``manifest.json`` → ``terrain_layout``
  that are not level ground (`centipede.analysis.crossing.obstacle_extent`): one gap,
  the three blocks and the 16 mm between them, the rough stretch, the flight of steps,
  the low-friction patch — one obstacle per run;
- **on** = [t_on, t_off): from the first sample with some body point (T_i or C_i) over
  the obstacle to one recording step after the last; L = t_off − t_on;
- **before** = [t_on − L, t_on) and **after** = [t_off, t_off + L): of equal length,
  just outside, each clipped to the recording (the head reaches a block at x = 0.05 m
  after ≈ 1 s, sooner than L); after is empty when the body never leaves the obstacle.

Gait per window (`WINDOW_METRICS`):

- ``wave_number_lags``: wave number (a), |Σ| of the neighbour pairs' circular mean lags
  over the step cycles starting in the window (`centipede.analysis.waves`); undefined
  when a pair has none there, or the window is shorter than `MIN_LAG_WINDOW`;
- ``wave_number_groups``: wave number (b), half the stance/swing boundaries, averaged
  over the window's samples (signal ``phase``);
- ``foothold_spacing`` (m): the distances between neighbouring footholds under the
  body, pooled over the window's samples (signal ``contact``);
- ``support_legs``: legs in contact, averaged over the samples (signal ``contact``);
- ``order_parameter``: the mean R_k of the body cycles lying wholly in the window
  (`centipede.analysis.order`, the whole run's median step period).

**The test.** The obstacle run of seed s has its contrast Δ_s = m(on) − m(before) (or
after − before). Flat ground has contrasts too: the gait fluctuates, and the windows
sit at different times of the run (the first second still carries the random initial
state). So the same windows — the same times — are cut from the flat run of the same
seed (same initial state, `centipede.initial_state`), giving Δ⁰_s, and the paired
difference D_s = Δ_s − Δ⁰_s is what the obstacle did beyond flat ground's fluctuation at
those times. Under H0 (the obstacle changes nothing) the obstacle run and the flat run
of a seed are exchangeable, so D_s is symmetric about 0: the **sign-flip test** of mean
D over the seeds, exact over all 2ⁿ sign patterns (n = 10: 1024; the smallest
two-sided p is 2/1024 ≈ 0.002). It assumes nothing about the distribution of D (a
mixed model would assume normal seed effects, with ten seeds and skewed metrics such as
a stalled gait's); the seeds are the units, so nothing is pseudo-replicated by
treating samples as independent. The size is the mean D with its bootstrap interval
over seeds (`centipede.analysis.statistics.bootstrap_interval`). A seed whose metric is
undefined in a window (legs that do not step: a stall) is left out and counted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

from centipede.analysis.crossing import obstacle_extent
from centipede.analysis.footholds import foothold_tolerance, footholds_under_body
from centipede.analysis.gait import STANCE, step_cycles
from centipede.analysis.order import cycle_resultants
from centipede.analysis.run_files import RunTables, load_run
from centipede.analysis.samples import BodySamples, body_samples, leg_samples
from centipede.analysis.statistics import bootstrap_interval
from centipede.analysis.support import support_counts
from centipede.analysis.waves import pair_lags, swing_groups, wave_number_from_pair_lags

WINDOWS = ("before", "on", "after")
WINDOW_METRICS = (
    "wave_number_lags",
    "wave_number_groups",
    "foothold_spacing",
    "support_legs",
    "order_parameter",
)
#: The shortest window (s) on which wave number (a) is reported: two step periods of
#: the flat gait (0.33 s). Measured on the flat runs (`lag_window_check`; flat_windows,
#: 10 seeds × 8 s, windows every 0.1 s from 1 s; docs/obstacle_tables.md): from 0.67 s
#: on, (a) is defined in ≥ 99.7 % of the windows, and its error against the run's last
#: half does not grow as the window shrinks (mean −0.08 … −0.09, s.d. 0.18 at 2 s,
#: 0.22 at 0.67 s: the gait's own drift and fluctuation, not the estimator's); at
#: 0.5 s 5 % of the windows leave a pair without a lag, at 0.33 s 35 %.
MIN_LAG_WINDOW = 0.67
#: Above this many seeds the sign-flip test draws `SIGN_FLIP_DRAWS` patterns instead
#: of enumerating all 2ⁿ.
EXACT_SIGN_FLIP_MAX = 16
SIGN_FLIP_DRAWS = 100_000


@dataclass(frozen=True)
class Windows:
    """[t_from, t_to) (s) of ``before``, ``on`` and ``after``; None where empty."""

    before: tuple[float, float] | None
    on: tuple[float, float]
    after: tuple[float, float] | None

    def get(self, name: str) -> tuple[float, float] | None:
        return {"before": self.before, "on": self.on, "after": self.after}[name]


def obstacle_windows(layout: list[dict[str, Any]], body: BodySamples, dt: float) -> Windows | None:
    """The three windows of the module docstring from the run's layout and body samples
    (``dt`` s, the recording step); None without an obstacle or if the body never
    reaches it."""
    extent = obstacle_extent(layout)
    if extent is None or body.t.size == 0:
        return None
    start, end = extent
    over = ((body.x >= start) & (body.x <= end)).any(axis=1)
    if not over.any():
        return None
    t = body.t
    t_on = float(t[over][0])
    last = int(np.flatnonzero(over)[-1])
    t_off = float(t[last]) + dt
    length = t_off - t_on
    t_first, t_end = float(t[0]), float(t[-1]) + dt
    before = (max(t_first, t_on - length), t_on) if t_on > t_first else None
    after = (t_off, min(t_end, t_off + length)) if last < t.size - 1 else None
    return Windows(before=before, on=(t_on, t_off), after=after)


@dataclass(frozen=True)
class GaitTracks:
    """What the window metrics read, per run: ``t`` (n_samples,) s; per sample the
    wave count (b) ``groups``, ``support`` legs; the foothold ``spacing`` (m) with the
    ``spacing_row`` (sample) of each; the step ``cycles``; the body cycles' ``order_start``
    (s) and ``order`` R_k with their ``period`` (s); ``n_legs``; ``t_end`` (s), one
    recording step after the last sample (the end of what was recorded)."""

    t: np.ndarray
    groups: np.ndarray
    support: np.ndarray
    spacing: np.ndarray
    spacing_row: np.ndarray
    cycles: pd.DataFrame
    order_start: np.ndarray
    order: np.ndarray
    period: float
    n_legs: int
    t_end: float


def gait_tracks(tables: RunTables) -> GaitTracks:
    """The tracks of a run from its recorded tables (an intact robot: lost legs are not
    renumbered here)."""
    n = tables.n_legs
    legs = leg_samples(tables.legs, n)
    cycles = step_cycles(tables.events, n)
    groups, _ = swing_groups(legs.phase == STANCE)
    tolerance = foothold_tolerance(tables.config["robot"]["foot_radius"])
    under = footholds_under_body(legs.foot_x, legs.contact, tolerance)
    period = float(cycles["period"].median()) if len(cycles) else math.nan
    t_first = float(legs.t[0]) if legs.t.size else 0.0
    t_last = float(legs.t[-1]) if legs.t.size else 0.0
    start, order, _ = cycle_resultants(cycles, n, t_first, t_last, period)
    return GaitTracks(
        t=legs.t,
        groups=groups,
        support=support_counts(legs.contact),
        spacing=under.spacing,
        spacing_row=under.row,
        cycles=cycles,
        order_start=start,
        order=order,
        period=period,
        n_legs=n,
        t_end=t_last + float(tables.config["sim"]["record_dt"]),
    )


def _mean(values: np.ndarray) -> float:
    v = values[np.isfinite(values)]
    return float(v.mean()) if v.size else math.nan


def window_metrics(tracks: GaitTracks, window: tuple[float, float] | None) -> dict[str, float]:
    """`WINDOW_METRICS` over [t_from, t_to) (NaN where undefined, without a window, or
    when the run's recording ends before t_to: a flat run shorter than the obstacle
    run is not compared over part of a window)."""
    if window is None or window[1] > tracks.t_end + 1e-9:
        return dict.fromkeys(WINDOW_METRICS, math.nan)
    a, b = window
    inside = (tracks.t >= a) & (tracks.t < b)
    rows = np.flatnonzero(inside)
    lags = _lags(tracks, a, b)
    whole = (tracks.order_start >= a) & (tracks.order_start + tracks.period <= b + 1e-9)
    in_rows = np.isin(tracks.spacing_row, rows)
    return {
        "wave_number_lags": lags if b - a >= MIN_LAG_WINDOW - 1e-9 else math.nan,
        "wave_number_groups": _mean(tracks.groups[inside].astype(float)),
        "foothold_spacing": _mean(tracks.spacing[in_rows]),
        "support_legs": _mean(tracks.support[inside].astype(float)),
        "order_parameter": _mean(tracks.order[whole]),
    }


def run_windows(tables: RunTables) -> Windows | None:
    """The windows of an obstacle run, from its layout and body samples."""
    body = body_samples(tables.body, tables.n_legs)
    layout = tables.manifest.get("terrain_layout", [])
    return obstacle_windows(layout, body, float(tables.config["sim"]["record_dt"]))


def window_rows(windows: Windows | None, obstacle: GaitTracks, flat: GaitTracks) -> pd.DataFrame:
    """One row per window (``window``, ``t_from``, ``t_to`` s) with each metric on the
    obstacle run (``<metric>``) and on the flat run at the same times (``flat_<metric>``)."""
    rows = []
    for name in WINDOWS:
        w = windows.get(name) if windows is not None else None
        on_obstacle = window_metrics(obstacle, w)
        on_flat = window_metrics(flat, w)
        rows.append(
            {
                "window": name,
                "t_from": w[0] if w else math.nan,
                "t_to": w[1] if w else math.nan,
                **on_obstacle,
                **{f"flat_{k}": v for k, v in on_flat.items()},
            }
        )
    return pd.DataFrame(rows)


def sign_flip_p(d: np.ndarray, seed: int = 0) -> float:
    """Two-sided p of the sign-flip test that the finite ``d`` are symmetric about 0,
    on their mean (`scipy.stats.permutation_test` of one sample flips signs): exact
    over all 2ⁿ patterns up to `EXACT_SIGN_FLIP_MAX` values, else `SIGN_FLIP_DRAWS`
    drawn from ``seed``; NaN without values, 1 when every value is 0 or there is one
    (its two sign patterns have the same |mean|)."""
    v = np.asarray(d, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return math.nan
    if v.size == 1 or not np.any(v):
        return 1.0
    exact = v.size <= EXACT_SIGN_FLIP_MAX
    result = stats.permutation_test(
        (v,),
        np.mean,
        permutation_type="samples",
        n_resamples=np.inf if exact else SIGN_FLIP_DRAWS,
        alternative="two-sided",
        rng=np.random.default_rng(seed),
    )
    return float(result.pvalue)


CONTRASTS = {"on − before": ("on", "before"), "after − before": ("after", "before")}


def contrast_tests(per_seed: pd.DataFrame, seed: int = 0) -> pd.DataFrame:
    """Per metric and contrast, over the seeds of one condition: ``seeds`` (with the
    contrast defined on both runs), ``undefined`` (without), the mean contrast on the
    obstacle runs (``obstacle``) and the flat runs (``flat``), the mean paired
    difference D (``difference``) with its 95 % bootstrap interval (``low``,
    ``high``) and the sign-flip ``p``. ``per_seed``: `window_rows` of each seed, with
    a ``seed`` column."""
    out = []
    wide = per_seed.pivot(index="seed", columns="window")
    for metric in WINDOW_METRICS:
        for label, (x, y) in CONTRASTS.items():
            obstacle = wide[(metric, x)] - wide[(metric, y)]
            flat = wide[(f"flat_{metric}", x)] - wide[(f"flat_{metric}", y)]
            d = (obstacle - flat).to_numpy(dtype=float)
            ok = np.isfinite(d)
            mean, low, high = bootstrap_interval(d[ok], seed)
            out.append(
                {
                    "metric": metric,
                    "contrast": label,
                    "seeds": int(ok.sum()),
                    "undefined": int((~ok).sum()),
                    "obstacle": _mean(obstacle.to_numpy(dtype=float)[ok]),
                    "flat": _mean(flat.to_numpy(dtype=float)[ok]),
                    "difference": mean,
                    "low": low,
                    "high": high,
                    "p": sign_flip_p(d[ok], seed),
                }
            )
    return pd.DataFrame(out)


def holm(p: np.ndarray) -> np.ndarray:
    """Holm's step-down adjustment of the p-values of one family (NaN kept out)."""
    p = np.asarray(p, dtype=float)
    out = np.full(p.size, np.nan)
    ok = np.flatnonzero(np.isfinite(p))
    order = ok[np.argsort(p[ok], kind="stable")]
    m = order.size
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[i]))
        out[i] = running
    return out


def paired_windows(obstacle_runs: dict[int, Path], flat_runs: dict[int, Path]) -> pd.DataFrame:
    """`window_rows` of every seed with an obstacle run and a flat run (run
    directories by seed), with ``seed`` and the window lengths; a seed without a flat
    run is left out (the pairing needs both)."""
    flat_tracks: dict[int, GaitTracks] = {}
    parts = []
    for seed in sorted(obstacle_runs):
        if seed not in flat_runs:
            continue
        tables = load_run(obstacle_runs[seed])
        if seed not in flat_tracks:
            flat_tracks[seed] = gait_tracks(load_run(flat_runs[seed]))
        rows = window_rows(run_windows(tables), gait_tracks(tables), flat_tracks[seed])
        parts.append(rows.assign(seed=seed, length=rows["t_to"] - rows["t_from"]))
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()


def lag_window_check(
    tracks: GaitTracks, lengths: tuple[float, ...], step: float, t_from: float
) -> pd.DataFrame:
    """How wave number (a) behaves on short windows of one run: for each length L (s),
    the windows [a, a + L) every ``step`` (s) from ``t_from`` to the end of the
    recording; per window ``wave_number_lags`` (whatever `MIN_LAG_WINDOW` says) and its
    ``error`` against (a) over the run's last half (the analysis window). Columns
    ``length``, ``start``, ``wave_number_lags``, ``error``."""
    half = ((tracks.t[0] + tracks.t_end) / 2, tracks.t_end) if tracks.t.size else (0.0, 0.0)
    reference = _lags(tracks, *half)
    rows = []
    for length in lengths:
        for a in np.arange(t_from, tracks.t_end - length + 1e-9, step):
            w = _lags(tracks, float(a), float(a + length))
            rows.append(
                {"length": length, "start": float(a), "wave_number_lags": w, "error": w - reference}
            )
    return pd.DataFrame(rows)


def _lags(tracks: GaitTracks, a: float, b: float) -> float:
    """Wave number (a) of the step cycles starting in [a, b) (s)."""
    cycles = tracks.cycles[(tracks.cycles["t"] >= a) & (tracks.cycles["t"] < b)]
    return abs(wave_number_from_pair_lags(pair_lags(cycles, tracks.n_legs)))
