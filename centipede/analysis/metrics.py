"""All metrics of one run: scalars for summary.json, time series for metrics.parquet.

Scalars describe the analysis window: the last `STEADY_FRACTION` (half) of the
recorded time, where a converged gait is steady (``converged`` says whether it is). A
run that stopped early (diverged, failed, killed and recovered) is analysed over what it
recorded; ``recording_complete`` is false and ``metric_warnings`` says so. Every
undefined value is None, with a warning saying why (definitions: `definitions.METRICS`
and docs/analysis.md).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from centipede.analysis.convergence import centred_mean, smoothing_window
from centipede.analysis.crossing import crossing_metrics, obstacle_validity
from centipede.analysis.definitions import METRICS, SERIES
from centipede.analysis.footholds import (
    follow_errors,
    foothold_tolerance,
    footholds,
    footholds_under_body,
)
from centipede.analysis.gait import STANCE, gait_events, step_cycles
from centipede.analysis.order import (
    CONFIRM_CYCLES,
    ORDER_QUANTILE,
    WINDOW_ORDERED_MIN,
    StrokeGeometry,
    convergence_cycle,
    cycle_order,
    initial_state_lags,
    null_quantile,
    order_series,
    persistence,
    steady_order_cycle,
)
from centipede.analysis.run_files import RunTables, load_run
from centipede.analysis.samples import body_samples, leg_samples
from centipede.analysis.speed import segment_length, speed_series, window_speed
from centipede.analysis.support import REGIONS, body_regions, support_counts, support_histogram
from centipede.analysis.validity import (
    ValiditySignals,
    body_force_per_sample,
    body_weight,
    metric_agreement,
    validity_metrics,
)
from centipede.analysis.waves import (
    lag_branch,
    pair_lags,
    retrograde_lag_fraction,
    spectral_wave_number,
    swing_groups,
    wave_direction,
    wave_number_from_pair_lags,
    windowed_wave_number_from_lags,
)
from centipede.leg_loss import front_neighbours
from centipede.manifest import write_json
from centipede.summary import summarize_files

#: Fraction of the recorded time, at its end, over which the scalars are computed.
STEADY_FRACTION = 0.5


def _renumbered(events: pd.DataFrame, working: np.ndarray, n_legs: int) -> pd.DataFrame:
    """The events of the ``working`` legs (1-based), each leg renumbered by its rank
    among them (1 … len(working)), so neighbour pairs skip the lost legs."""
    rank = np.zeros(n_legs + 1, dtype=np.int64)
    rank[working] = np.arange(1, working.size + 1)
    leg = events["leg"].to_numpy(dtype=np.int64)
    valid = (leg >= 1) & (leg <= n_legs)
    keep = valid & (rank[np.where(valid, leg, 0)] > 0)
    return events[keep].assign(leg=rank[leg[keep]])


def run_metrics(run_dir: Path) -> tuple[dict[str, Any], pd.DataFrame]:
    """Scalar metrics (JSON-serialisable, the keys of `METRICS`) and their time series
    (the columns of `SERIES`, one row per sample) of a run directory, from its files."""
    return compute_metrics(load_run(Path(run_dir)))


def write_metrics(run_dir: Path) -> dict[str, Any]:
    """Analyse a run directory again: merge the scalars into summary.json and write the
    series to metrics.parquet (each atomically: a temporary file, then `os.replace`).
    A run without summary.json (killed outright, then recovered) gets one made by
    `centipede.summary.summarize_files` with the manifest's status. Raises
    FileNotFoundError without legs.parquet. Returns the scalars."""
    run_dir = Path(run_dir)
    if not (run_dir / "legs.parquet").exists():
        raise FileNotFoundError(
            f"{run_dir} has no legs.parquet (a run killed outright: "
            f"centipede.recording.recover_partial turns its streams "
            f"into Parquet first)"
        )
    tables = load_run(run_dir)
    scalars, series = compute_metrics(tables)
    summary = dict(tables.summary) or {
        "status": tables.manifest.get("status"),
        "reason": tables.manifest.get("reason"),
        **summarize_files(run_dir),
    }
    summary.update(scalars)
    tmp = run_dir / "metrics.parquet.tmp"
    series.to_parquet(tmp, index=False)
    os.replace(tmp, run_dir / "metrics.parquet")
    write_json(run_dir / "summary.json", summary)
    return scalars


def read_metrics_series(run_dir: Path) -> pd.DataFrame | None:
    """metrics.parquet of a run directory, None if it has none."""
    path = Path(run_dir) / "metrics.parquet"
    return pd.read_parquet(path) if path.exists() else None


def has_metrics(summary: dict[str, Any]) -> bool:
    """Whether a summary holds every current metric (else it predates them)."""
    return all(key in summary for key in METRICS)


def _num(x: Any) -> float | None:
    """A finite float, else None (the JSON form of an undefined number)."""
    x = float(x)
    return x if math.isfinite(x) else None


def _mean(a: np.ndarray) -> float:
    a = a[np.isfinite(a)]
    return float(a.mean()) if a.size else float("nan")


def _undefined(warnings: list[str]) -> tuple[dict[str, Any], pd.DataFrame]:
    scalars: dict[str, Any] = {key: None for key in METRICS}
    scalars["metric_warnings"] = warnings
    return scalars, pd.DataFrame({c: pd.Series(dtype=float) for c in SERIES})


def compute_metrics(
    tables: RunTables, steady_fraction: float = STEADY_FRACTION
) -> tuple[dict[str, Any], pd.DataFrame]:
    """The metrics of `run_metrics` from tables already read (pure)."""
    warnings = [f"{name} is missing" for name in tables.missing]
    cfg = tables.config
    n = tables.n_legs
    legs = leg_samples(tables.legs, n)
    t = legs.t
    if not cfg:
        return _undefined(warnings + ["no config (manifest.json): every metric is undefined"])
    if t.size == 0:
        return _undefined(warnings + ["no samples recorded: every metric is undefined"])

    window_start = float(t[-1] - steady_fraction * (t[-1] - t[0]))
    window_end = float(t[-1])
    late = t >= window_start
    sim = cfg["sim"]
    complete = bool(window_end >= sim["duration"] - sim["record_dt"] / 2)
    if not complete:
        warnings.append(
            f"the recording stops at t = {window_end:.3f} s of "
            f"{sim['duration']:g} s: metrics cover the recorded part"
        )

    # Lost legs: the gait is that of the legs working through the window, numbered
    # head to tail without the lost ones (the controller's chain of legs in front).
    lost_late = legs.lost[late].any(axis=0)
    working = np.flatnonzero(~lost_late) + 1
    n_w = int(working.size)
    cfg_ctrl = cfg.get("controller", {})
    front = front_neighbours(legs.lost, cfg_ctrl.get("lost_front_neighbour", "nearest"))

    # Steps (phase).
    cycles_all = step_cycles(_renumbered(tables.events, working, n), n_w)
    cycles = cycles_all[cycles_all["t"] >= window_start]
    stepped = set(working[cycles["leg"].to_numpy(dtype=np.int64) - 1].tolist())
    without_steps = [int(leg) for leg in working if leg not in stepped]
    step_period = float(cycles["period"].median()) if len(cycles) else math.nan
    duty = _mean(cycles["duty_factor"].to_numpy(dtype=float))
    window = smoothing_window(step_period)

    # Waves (phase). A wave along the body needs every leg to step.
    waves_defined = n_w >= 2 and not without_steps
    if n_w < 2:
        warnings.append("one working leg: there is no wave along the body")
    elif without_steps:
        warnings.append(
            f"legs {without_steps} have no complete step cycle in the window: "
            f"wave numbers, direction and convergence are undefined"
        )
    stance = legs.phase[:, working - 1] == STANCE
    groups_inst, plain_groups = swing_groups(stance)
    spectral_inst = spectral_wave_number(stance)
    lags = pair_lags(cycles, n_w)
    signed = wave_number_from_pair_lags(lags) if waves_defined else math.nan
    branch = lag_branch(lags) if math.isfinite(signed) else 0.0
    if waves_defined and not math.isfinite(signed):
        warnings.append(
            "a neighbour pair has no phase lag in the window: wave number (a) "
            "and the direction are undefined"
        )

    # Footholds (contact).
    tolerance = foothold_tolerance(cfg["robot"]["foot_radius"])
    touchdowns = gait_events(legs, tables.events, "contact")
    td_late = touchdowns[(touchdowns["kind"] == "touchdown") & (touchdowns["t"] >= window_start)]
    under = footholds_under_body(legs.foot_x, legs.contact, tolerance)
    spacing = under.spacing[late[under.row]]
    spacing_mean = float(spacing.mean()) if spacing.size else math.nan
    used = footholds(td_late, tolerance)
    follow = follow_errors(td_late, legs.foot_x, legs.contact, t, front)
    error = follow["error"].to_numpy(dtype=float)
    error = error[np.isfinite(error)]

    # Support (contact).
    counts = support_counts(legs.contact)
    regions = body_regions(n)
    region_counts = {r: support_counts(legs.contact, regions[r]) for r in REGIONS}

    # Speed (body).
    body = body_samples(tables.body, n)
    centroid = body.centroid_x()
    speed = window_speed(body.t, centroid, window_start, window_end)
    segment = segment_length(cfg)
    body_length, leg_span = n * segment, (n - 1) * segment
    stride = speed * step_period

    # Order and convergence (phase).
    groups_smooth = centred_mean(t, groups_inst, window)
    spacing_smooth = centred_mean(t, under.mean_spacing, window)
    # Body cycles last the whole run's median period: a disrupted stretch whose legs
    # chatter (many short spurious cycles) would otherwise shorten them all.
    whole_period = float(cycles_all["period"].median()) if len(cycles_all) else math.nan
    seed = int(tables.manifest.get("seed") or 0)
    cc = cfg.get("controller", {})
    geometry = StrokeGeometry(
        x_pep=float(cc.get("x_pep", math.nan)),
        x_aep=float(cc.get("x_aep", math.nan)),
        spacing=segment_length(cfg),
        duty=duty if math.isfinite(duty) else 0.5,
    )
    rng = np.random.default_rng(seed)
    # The null of the working legs: as if they were an intact robot of n_w legs (with
    # lost legs their spacing is wider; the null keeps the segment: an approximation).
    # One neighbour pair has R = 1 whatever its lag, and so has every draw of the null
    # (its quantile then rounds to 1 + 2⁻⁵², above any R): order needs two pairs.
    geometry_known = all(
        math.isfinite(v) for v in (geometry.x_pep, geometry.x_aep, geometry.spacing)
    )
    null_defined = n_w >= 3 and geometry_known
    null = (
        initial_state_lags(rng, n_w, geometry) if null_defined else np.zeros((1, max(n_w - 1, 0)))
    )
    order = cycle_order(
        cycles_all,
        n_w,
        float(t[0]),
        window_end,
        whole_period,
        null,
        rng,
    )
    if not null_defined:
        order = cycle_order(cycles_all.iloc[:0], n_w, 0.0, 0.0, math.nan, null, rng)
        why = (
            "the config lacks x_pep, x_aep or the segment"
            if not geometry_known
            else f"{n_w} working leg(s): one neighbour pair at most, whose order R is 1 "
            "whatever its lag"
        )
        warnings.append(f"order and convergence undefined: {why}")
    late_cycles = order.start >= window_start
    late_defined = late_cycles & np.isfinite(order.order)
    judged = waves_defined and bool(np.isfinite(order.order[late_cycles]).any())
    first = convergence_cycle(order.ordered) if judged else None
    conv_time = float(order.start[first]) if first is not None else None
    window_ordered = float(order.ordered[late_defined].mean()) if judged else math.nan
    settled = conv_time is not None and conv_time <= window_start
    converged = (settled and window_ordered >= WINDOW_ORDERED_MIN) if judged else None
    kept = persistence(order, first) if first is not None else None
    steady = steady_order_cycle(order, window_start) if judged else None
    if waves_defined and null_defined and not judged:
        warnings.append(
            "convergence undefined: no body cycle of the analysis window has enough "
            "neighbour lags to judge its order"
        )
    elif judged and not settled:
        warnings.append(
            f"not converged: no {CONFIRM_CYCLES} consecutive body cycles with the "
            f"neighbour-lag order R above the null's {ORDER_QUANTILE:.0%} quantile "
            f"starting by the window start {window_start:.2f} s"
        )
    elif judged and not converged:
        warnings.append(
            f"not converged: ordered by {conv_time:.2f} s, but only "
            f"{window_ordered:.0%} of the analysis window's body cycles are ordered "
            f"(at least {WINDOW_ORDERED_MIN:.0%} needed)"
        )
    threshold = null_quantile(null, n_w - 1, rng) if null_defined else math.nan

    # Physical validity (contact, body, phase).
    signals = ValiditySignals(
        t=t,
        foot_force=legs.normal_force,
        contact=legs.contact,
        foot_x=legs.foot_x,
        body_force=body_force_per_sample(tables.body, t),
        centroid=np.interp(t, body.t, centroid) if body.t.size else np.full(t.size, np.nan),
        weight=body_weight(cfg),
        v_ref=float(cc.get("v_stance", math.nan)) * float(cc.get("l_bar", math.nan)),
        tolerance=tolerance,
        dt=float(sim["record_dt"]),
        events=tables.events,
    )
    validity = validity_metrics(signals, float(t[0]), window_end)
    if validity["physically_valid"] is None:
        warnings.append("physical validity undefined: the config lacks masses or speeds")
    elif not validity["physically_valid"]:
        warnings.append(f"physically invalid run: {', '.join(validity['validity_failures'])}")

    wave_lags = abs(signed)
    support_duty = counts[late].mean() / (duty * n_w)
    agreement = metric_agreement(
        [
            _num(wave_lags) if waves_defined else None,
            _num(groups_inst[late].mean()) if waves_defined else None,
            _num(_mean(spectral_inst[late])) if waves_defined else None,
        ],
        _num(support_duty),
    )
    if agreement["gait_metrics_consistent"] is False:
        warnings.append(
            f"the gait metrics disagree: wave numbers (a)–(c) spread "
            f"{agreement['wave_number_spread']:.2f} waves, support / (duty·N) off 1 by "
            f"{agreement['support_duty_deviation']:.2f}"
        )
    layout = tables.manifest.get("terrain_layout", [])

    def judge(t_from: float, t_to: float) -> dict[str, Any]:
        return validity_metrics(signals, t_from, t_to)

    scalars: dict[str, Any] = {
        "window_start": window_start,
        "window_end": window_end,
        "recording_complete": complete,
        "metric_warnings": warnings,
        "n_step_cycles": int(len(cycles)),
        "step_period": _num(step_period),
        "duty_factor": _num(duty),
        "legs_without_steps": without_steps,
        "phase_lag_mean": _num(signed / (n_w - 1)) if waves_defined else None,
        "retrograde_lag_fraction": _num(retrograde_lag_fraction(cycles)),
        "wave_number_lags": _num(wave_lags),
        "wave_number_groups": _num(groups_inst[late].mean()) if waves_defined else None,
        "wave_number_spectral": _num(_mean(spectral_inst[late])) if waves_defined else None,
        "swing_groups_mean": _num(plain_groups[late].mean()),
        "wave_direction": wave_direction(signed),
        "foothold_tolerance": tolerance,
        "footholds_used": int(len(used)),
        "touchdowns_per_foothold": _num(used["touchdowns"].mean()) if len(used) else None,
        "footholds_under_body_mean": _num(under.count[late].mean()),
        "foothold_spacing_mean": _num(spacing_mean),
        "foothold_spacing_cv": _num(spacing.std() / spacing_mean) if spacing.size else None,
        "follow_error_mean": _num(_mean(error)),
        "follow_error_abs_mean": _num(_mean(np.abs(error))),
        "touchdowns_on_front_foothold": _num((np.abs(error) <= tolerance).sum() / len(follow))
        if len(follow)
        else None,
        "support_legs_mean": _num(counts[late].mean()),
        "support_legs_min": int(counts[late].min()),
        "support_legs_max": int(counts[late].max()),
        "support_histogram": support_histogram(counts[late], n),
        "support_regions": regions,
        **{
            f"support_{r}_{stat}": (_num(c[late].mean()) if stat == "mean" else int(c[late].min()))
            for r, c in region_counts.items()
            for stat in ("mean", "min")
        },
        "body_length": _num(body_length),
        "leg_span": _num(leg_span),
        "speed": _num(speed),
        "speed_body_lengths_per_s": _num(speed / body_length),
        "stride_length": _num(stride),
        "speed_body_lengths_per_cycle": _num(stride / body_length),
        "smoothing_window": window,
        "order_parameter_mean": _num(_mean(order.order[late_cycles])) if judged else None,
        "order_parameter_first": _num(order.order[0]) if judged and order.order.size else None,
        "order_threshold": _num(threshold),
        "order_cycles": int(np.isfinite(order.order).sum()),
        "ordered_fraction": _num(window_ordered) if judged else None,
        "converged": converged,
        "convergence_time": conv_time,
        "convergence_cycles": _num(conv_time / order.period) if conv_time is not None else None,
        "steady_order_time": float(order.start[steady]) if steady is not None else None,
        "order_persistence": _num(kept.fraction) if kept else None,
        "order_lapses": kept.lapses if kept else None,
        "order_longest_lapse": _num(kept.longest_lapse) if kept else None,
        "wave_spacing_ratio": _num(wave_lags * spacing_mean / leg_span),
        "lost_legs": [int(leg) for leg in np.flatnonzero(legs.lost[-1]) + 1],
        "support_duty_ratio": _num(support_duty),
        **agreement,
        **validity,
        **crossing_metrics(
            layout,
            body,
            float(tables.body["normal_force"].max()) if len(tables.body) else 0.0,
            t,
            counts,
            validity=judge,
        ),
        "obstacle_validity": obstacle_validity(layout, body, judge),
    }
    series = pd.DataFrame(
        {
            "t": t,
            "support_legs": counts,
            **{f"support_{r}": c for r, c in region_counts.items()},
            "swing_groups": plain_groups,
            "wave_number_groups": groups_inst,
            "wave_number_groups_smooth": groups_smooth,
            "wave_number_spectral": spectral_inst,
            "wave_number_lags": windowed_wave_number_from_lags(cycles_all, n_w, t, window, branch),
            "footholds_under_body": under.count,
            "foothold_spacing": under.mean_spacing,
            "foothold_spacing_smooth": spacing_smooth,
            "order_parameter": order_series(order, t),
            "speed": np.interp(t, body.t, speed_series(body.t, centroid, window))
            if body.t.size
            else np.full(t.size, np.nan),
        }
    )
    return scalars, series
