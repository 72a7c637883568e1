"""Physical validity of a run or of an obstacle crossing, from the recorded files.

A metric of a gait is only worth reporting if the gait is one a walking animal could
show. Each criterion below has a threshold; a stretch of the run (the whole run, or the
samples during which the body is over an obstacle) is **physically valid** when it
meets all of them. The thresholds were calibrated on flat ground on both engines
(`robot.n_legs=20 sim.duration=20`, seeds 0–2, `engine=mujoco` and `engine=pybullet`;
"flat" below gives MuJoCo's numbers, then PyBullet's; all of them are in
docs/analysis.md, "Physical validity"):

- **airborne**: a sample at which no foot and no body point has a normal force > 0
  (legs.normal_force, body.normal_force). A walking gait has no flight phase: flat
  runs never show one (at least 3 (MuJoCo), 4 (PyBullet) feet loaded at every one of
  6000 samples per engine). Valid:
  no airborne sample (`AIRBORNE_MAX` 0 s). Durations count samples × record_dt, so an
  airborne spell shorter than one recording step (10 ms) can be missed;
- **peak leg load**: the largest foot normal force over the body weight
  m_total·g. Flat: 0.64–0.77; 1.02–1.16 with PyBullet's hard contacts (impacts).
  Valid: ≤ `LOAD_MAX` = 2 body weights, 1.7 times the flat maximum of either engine
  (the rough-ground failure that motivated this loads hind legs to ≈ 3–3.5);
- **stance slip**: per stance by ``contact`` (a run of ≥ 2 samples in contact), the
  slide |x_end − x_start| of its foot; and the foot speed between consecutive samples in
  contact. A slide longer than the foothold tolerance (3 foot radii, 0.9 mm) takes the
  foot off the foothold a follower is aimed at. Flat: 0.9–1.1 % of stances slide that
  far (median 0.13 mm, maximum 2.8 mm); 3.4–3.5 % with PyBullet (maximum 4.0 mm).
  Valid: at most `SLIP_FRACTION_MAX` = 5 % of the stances (the stalled gap-edge runs
  slide ≈ 5 mm per stance);
- **stall**: the C_i centroid's speed over a centred `STALL_WINDOW` (1 s, three step
  cycles) below `STALL_FRACTION` (¼) of the kinematic speed V_stance·L̄ (a stance foot
  fixed while its leg turns at V_stance: 40 mm/s by Table 1; flat runs walk at
  46–51 mm/s over any such window on either engine, 1.15–1.3 V_stance·L̄). Valid: no
  stalled sample. Without V_stance or L̄ in the config the stall is not judged (None,
  and so is ``physically_valid``);
- **edge chatter**: a B1/B2 alternation is a pair of consecutive transitions of one leg,
  one by B1 (contact lost) and one by B2 (contact gained), less than `CHATTER_INTERVAL`
  (20 ms, a fifth of the shortest stance of the flat gait, ≈ 0.1 s) apart: the foot
  flickers on an edge. The burst is the most alternations of one leg within any
  `CHATTER_WINDOW` (1 s) of the stretch — a count, so that a short stretch (one
  obstacle) is judged as a long one. Flat: up to 29 on one leg (leg 2) in 20 s, at most
  5 within one second (4–5 over seeds 0–2; PyBullet: 0–2). Valid: a burst of at most
  `CHATTER_BURST_MAX` = 10, twice the flat maximum (a stalled 16 mm gap edge: 187 in
  one second, 666 in the run);
- **metric disagreement** (whole run only, over the analysis window): the spread
  max − min of the three wave numbers (a), (b), (c) (flat: 0.13–0.32 waves; PyBullet
  0.49–0.63, its spectral estimate (c) runs high) at most `WAVE_SPREAD_MAX` = 1 wave,
  and |support / (duty·N) − 1| (flat: 0.045–0.053; PyBullet 0.052–0.057) at most
  `SUPPORT_DUTY_MAX` = 0.15. These say the three wave estimates and the two stance
  signals describe one gait; they are a consistency check (``gait_metrics_consistent``),
  not a condition of physical validity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from centipede.analysis.order import runs
from centipede.analysis.speed import speed_series

AIRBORNE_MAX = 0.0
LOAD_MAX = 2.0
SLIP_FRACTION_MAX = 0.05
STALL_WINDOW = 1.0
STALL_FRACTION = 0.25
CHATTER_INTERVAL = 0.02
CHATTER_WINDOW = 1.0
CHATTER_BURST_MAX = 10
WAVE_SPREAD_MAX = 1.0
SUPPORT_DUTY_MAX = 0.15

#: Keys of `validity_metrics`, with the prefix each scope puts before them.
VALIDITY_KEYS = (
    "airborne_time",
    "airborne_longest",
    "airborne_intervals",
    "peak_leg_load",
    "slide_per_stance_mean",
    "slide_per_stance_max",
    "slipping_stance_fraction",
    "stance_foot_speed_p95",
    "stall_time",
    "stall_longest",
    "chatter_burst_max",
    "chatter_alternations",
    "physically_valid",
    "validity_failures",
)


@dataclass(frozen=True)
class ValiditySignals:
    """What the criteria read, per sample (n_samples,) or (n_samples, n_legs).

    ``t`` s; ``foot_force`` N; ``contact`` bool; ``foot_x`` m; ``body_force`` N, the
    largest body-point normal force at the sample; ``centroid`` m; ``weight`` N (NaN
    when the config lacks the masses); ``v_ref`` m/s, V_stance·L̄; ``tolerance`` m, the
    foothold tolerance; ``dt`` s, the recording step; ``events`` the phase transitions.
    """

    t: np.ndarray
    foot_force: np.ndarray
    contact: np.ndarray
    foot_x: np.ndarray
    body_force: np.ndarray
    centroid: np.ndarray
    weight: float
    v_ref: float
    tolerance: float
    dt: float
    events: pd.DataFrame


def body_weight(config: dict[str, Any]) -> float:
    """m_total·g (N): N leg bases and feet, N + 1 pitch joints; NaN without masses."""
    r, sim = config.get("robot", {}), config.get("sim", {})
    try:
        n = int(r["n_legs"])
        mass = n * (r["mass_c"] + r["mass_foot"]) + (n + 1) * r["mass_t"]
        return float(mass * sim["gravity"])
    except KeyError:
        return math.nan


def body_force_per_sample(body: pd.DataFrame, t: np.ndarray) -> np.ndarray:
    """Largest body-point normal force (N) at each leg sample time ``t``; 0 where the
    body table has no row."""
    if body.empty:
        return np.zeros(t.size)
    peak = body.groupby("t", observed=True)["normal_force"].max()
    return peak.reindex(t, fill_value=0.0).to_numpy(dtype=float)


def stance_slides(contact: np.ndarray, foot_x: np.ndarray) -> np.ndarray:
    """|x_end − x_start| (m) of every stance by ``contact`` of ≥ 2 samples, all legs."""
    out = []
    for leg in range(contact.shape[1]):
        x = foot_x[:, leg]
        out += [abs(x[b - 1] - x[a]) for a, b in runs(contact[:, leg]) if b - a >= 2]
    return np.asarray(out, dtype=float)


def chatter_times(
    events: pd.DataFrame, n_legs: int, t_from: float, t_to: float
) -> list[np.ndarray]:
    """Per leg (list index = leg − 1), the times (s) of its B1/B2 alternations shorter
    than `CHATTER_INTERVAL` whose later transition lies in [t_from, t_to]."""
    out = [np.zeros(0) for _ in range(n_legs)]
    ev = events.sort_values(["leg", "t"], kind="stable")
    for leg, g in ev.groupby("leg", observed=True):
        if not 1 <= int(leg) <= n_legs:
            continue
        t = g["t"].to_numpy(dtype=float)
        rule = g["rule"].astype(str).to_numpy()
        pair = ((rule[1:] == "B1") & (rule[:-1] == "B2")) | (
            (rule[1:] == "B2") & (rule[:-1] == "B1")
        )
        short = pair & (np.diff(t) < CHATTER_INTERVAL) & (t[1:] >= t_from) & (t[1:] <= t_to)
        out[int(leg) - 1] = t[1:][short]
    return out


def chatter_burst(times: list[np.ndarray]) -> int:
    """The most alternations of one leg within any `CHATTER_WINDOW` (half-open)."""
    best = 0
    for t in times:
        if t.size:
            best = max(
                best, int((np.searchsorted(t, t + CHATTER_WINDOW) - np.arange(t.size)).max())
            )
    return best


def _num(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def validity_metrics(s: ValiditySignals, t_from: float, t_to: float) -> dict[str, Any]:
    """The criteria over the samples in [t_from, t_to] (the keys of `VALIDITY_KEYS`;
    see the module for each threshold). ``validity_failures`` lists the criteria that
    fail; ``physically_valid`` is None when a criterion cannot be judged (no samples,
    no masses, no reference speed)."""
    inside = (s.t >= t_from) & (s.t <= t_to)
    if not inside.any():
        out: dict[str, Any] = dict.fromkeys(VALIDITY_KEYS)
        out["validity_failures"] = []
        return out
    force, contact, foot_x = s.foot_force[inside], s.contact[inside], s.foot_x[inside]
    airborne = ~(force > 0).any(axis=1) & ~(s.body_force[inside] > 0)
    spells = [b - a for a, b in runs(airborne)]
    peak = float(np.nanmax(force)) / s.weight if force.size else math.nan
    slides = stance_slides(contact, foot_x)
    both = contact[1:] & contact[:-1]
    speeds = np.abs(np.diff(foot_x, axis=0))[both] / s.dt
    window_speed = speed_series(s.t, s.centroid, STALL_WINDOW)[inside]
    # Without a reference speed (a config with no controller section) a stall cannot be
    # judged: NaN compares False, which would pass every run as "never stalled".
    judge_stall = math.isfinite(s.v_ref)
    stalled = window_speed < STALL_FRACTION * s.v_ref
    stall_spells = [b - a for a, b in runs(stalled)]
    chatter = chatter_times(s.events, contact.shape[1], t_from, t_to)
    burst = chatter_burst(chatter)
    slipping = float((slides > s.tolerance).mean()) if slides.size else math.nan
    out = {
        "airborne_time": len(airborne.nonzero()[0]) * s.dt,
        "airborne_longest": max(spells, default=0) * s.dt,
        "airborne_intervals": len(spells),
        "peak_leg_load": _num(peak),
        "slide_per_stance_mean": _num(float(slides.mean())) if slides.size else None,
        "slide_per_stance_max": _num(float(slides.max())) if slides.size else None,
        "slipping_stance_fraction": _num(slipping),
        "stance_foot_speed_p95": _num(float(np.quantile(speeds, 0.95))) if speeds.size else None,
        "stall_time": int(stalled.sum()) * s.dt if judge_stall else None,
        "stall_longest": max(stall_spells, default=0) * s.dt if judge_stall else None,
        "chatter_burst_max": burst,
        "chatter_alternations": sum(t.size for t in chatter),
    }
    checks = {
        "airborne": out["airborne_longest"] <= AIRBORNE_MAX,
        "peak_leg_load": peak <= LOAD_MAX if math.isfinite(peak) else None,
        "stance_slip": slipping <= SLIP_FRACTION_MAX if math.isfinite(slipping) else True,
        "stall": out["stall_longest"] == 0 if judge_stall else None,
        "edge_chatter": burst <= CHATTER_BURST_MAX,
    }
    failures = [name for name, ok in checks.items() if ok is False]
    out["physically_valid"] = None if None in checks.values() else not failures
    out["validity_failures"] = failures
    return out


def metric_agreement(
    wave_numbers: list[float | None], support_duty_ratio: float | None
) -> dict[str, Any]:
    """``wave_number_spread`` (waves), ``support_duty_deviation`` and
    ``gait_metrics_consistent`` (None when a value is undefined)."""
    w = [x for x in wave_numbers if x is not None]
    spread = max(w) - min(w) if len(w) == len(wave_numbers) and w else None
    deviation = abs(support_duty_ratio - 1.0) if support_duty_ratio is not None else None
    consistent = (
        None
        if spread is None or deviation is None
        else bool(spread <= WAVE_SPREAD_MAX and deviation <= SUPPORT_DUTY_MAX)
    )
    return {
        "wave_number_spread": spread,
        "support_duty_deviation": deviation,
        "gait_metrics_consistent": consistent,
    }
