"""Hand-built run tables with known answers: a travelling-wave gait on a time grid.

Time runs in integer ticks of ``dt`` (the recording step), so that every touchdown and
lift-off falls exactly on a sample and the answers are exact, not approximate:

- leg i (1 = head) touches down at ticks (i − 1)·lag + m·period (any integer m) and
  stands for ``stance`` ticks: duty factor stance / period, neighbour lag
  Δφ = lag / period (negative lag: the leg behind steps first, a direct wave), so the
  wave number over the N − 1 pairs is (N − 1)·|lag| / period;
- the body moves forward at ``speed``; by default the follow-the-leader speed
  segment / (|lag|·dt), at which leg i+1 reaches the point where leg i landed exactly
  when it lands there itself: all legs share footholds, spaced one stride
  (speed·period·dt) apart;
- a stance foot stays on its foothold, placed half a stance stroke ahead of its leg
  base; a swing foot moves in a straight line (lifted by 1 mm) to its next foothold; in
  the last fifth of the swing the leg follows (phase 2) for legs 2 … N.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from centipede.analysis.run_files import RunTables
from centipede.summary import summarize_files

T_TO_C = C_TO_T = 2.0e-3
SEGMENT = T_TO_C + C_TO_T
FOOT_RADIUS = 0.3e-3
BODY_HEIGHT = 8.0e-3
N_CONTACT = 4.0e-4
#: The default robot's masses (kg): 2.23 g, a weight of 21.9 mN, at N = 20.
MASS_C, MASS_T, MASS_FOOT, GRAVITY = 6.0e-5, 3.0e-5, 2.0e-5, 9.81
#: Table 1's V_stance (rad/s) and the default L̄ (m): V_stance·L̄ = 40 mm/s.
V_STANCE, L_BAR = 5.0, 8.0e-3
#: Table 1's stroke limits (m).
X_AEP = X_PEP = 4.6e-3


def config(n_legs: int, duration: float, dt: float) -> dict:
    """The manifest config fields the analysis reads."""
    return {
        "robot": {
            "n_legs": n_legs,
            "t_to_c": T_TO_C,
            "c_to_t": C_TO_T,
            "foot_radius": FOOT_RADIUS,
            "mass_c": MASS_C,
            "mass_t": MASS_T,
            "mass_foot": MASS_FOOT,
        },
        "controller": {
            "n_contact": N_CONTACT,
            "v_stance": V_STANCE,
            "l_bar": L_BAR,
            "x_aep": X_AEP,
            "x_pep": X_PEP,
        },
        "sim": {"duration": duration, "record_dt": dt, "gravity": GRAVITY},
    }


def wave_gait(
    n_legs: int = 20,
    period: int = 38,
    stance: int = 19,
    lag: int = 4,
    n_ticks: int = 1901,
    dt: float = 0.01,
    speed: float | None = None,
) -> RunTables:
    """Tables of the travelling-wave gait (times in ticks of ``dt`` s, see module)."""
    if speed is None:
        speed = SEGMENT / (abs(lag) * dt) if lag else 0.02
    k = np.arange(n_ticks)
    legs_idx = np.arange(n_legs)
    offset = (legs_idx * lag) % period  # (n_legs,)
    since = (k[:, None] - offset[None, :]) % period  # ticks since touchdown
    last_td = k[:, None] - since
    x_c = speed * dt * k[:, None] - legs_idx[None, :] * SEGMENT  # (n_ticks, n_legs)
    reach = 0.5 * speed * dt * stance  # half a stance stroke

    def base_x(tick: np.ndarray) -> np.ndarray:
        return speed * dt * tick - legs_idx[None, :] * SEGMENT

    in_stance = since < stance
    progress = np.clip((since - stance) / (period - stance), 0.0, 1.0)
    lift_x = base_x(last_td + stance) - reach
    next_x = base_x(last_td + period) + reach
    foot_x = np.where(in_stance, base_x(last_td) + reach, lift_x + progress * (next_x - lift_x))
    foot_z = FOOT_RADIUS + np.where(in_stance, 0.0, 1e-3 * np.sin(np.pi * progress))
    following = ~in_stance & (progress >= 0.8) & (legs_idx[None, :] >= 1)
    phase = np.where(in_stance, 0, np.where(following, 2, 1)).astype(np.int8)
    return _tables(
        n_legs,
        k * dt,
        phase,
        in_stance,
        foot_x,
        foot_z,
        x_c,
        dt,
        n_ticks,
        _events(n_legs, period, stance, offset, n_ticks, dt, foot_x, x_c),
    )


def _events(
    n_legs: int,
    period: int,
    stance: int,
    offset: np.ndarray,
    n_ticks: int,
    dt: float,
    foot_x: np.ndarray,
    x_c: np.ndarray,
) -> pd.DataFrame:
    """Touchdowns (C3, head: B2), lift-offs (B1) and follow starts (C1) at ticks ≥ 1."""
    swing = period - stance
    follow_at = stance + int(np.ceil(0.8 * swing))
    rows = []
    for i in range(n_legs):
        for td in range(offset[i] - period, n_ticks, period):
            for tick, frm, to, rule in (
                (td, 2 if i else 1, 0, "C3" if i else "B2"),
                (td + stance, 0, 1, "B1"),
                (td + follow_at, 1, 2, "C1"),
            ):
                if rule == "C1" and i == 0:
                    continue
                if 1 <= tick < n_ticks:
                    rows.append(
                        (
                            tick * dt,
                            i + 1,
                            frm,
                            to,
                            rule,
                            foot_x[tick, i],
                            FOOT_RADIUS,
                            foot_x[tick, i] - x_c[tick, i],
                        )
                    )
    events = pd.DataFrame(
        rows, columns=["t", "leg", "from", "to", "rule", "foot_x", "foot_z", "x_l"]
    )
    return events.sort_values(["t", "leg"], kind="stable").reset_index(drop=True)


def _tables(
    n_legs: int,
    t: np.ndarray,
    phase: np.ndarray,
    contact: np.ndarray,
    foot_x: np.ndarray,
    foot_z: np.ndarray,
    x_c: np.ndarray,
    dt: float,
    n_ticks: int,
    events: pd.DataFrame,
) -> RunTables:
    n_s = t.size
    legs = pd.DataFrame(
        {
            "t": np.repeat(t, n_legs),
            "leg": np.tile(np.arange(1, n_legs + 1), n_s).astype(np.int16),
            "phase": phase.ravel(),
            "wait": np.zeros(n_s * n_legs, dtype=bool),
            "foot_x": foot_x.ravel(),
            "foot_z": foot_z.ravel(),
            "x_l": (foot_x - x_c).ravel(),
            "normal_force": np.where(contact, 10 * N_CONTACT, 0.0).ravel(),
            "contact": contact.ravel(),
        }
    )
    body_x = np.empty((n_s, 2 * n_legs + 1))
    body_x[:, 1::2] = x_c
    body_x[:, 0:-1:2] = x_c + T_TO_C
    body_x[:, -1] = x_c[:, -1] - C_TO_T
    points = np.array(["T", "C"] * n_legs + ["T"])
    index = np.concatenate([[j // 2 + 1 for j in range(2 * n_legs)], [n_legs + 1]])
    body = pd.DataFrame(
        {
            "t": np.repeat(t, 2 * n_legs + 1),
            "point": np.tile(points, n_s),
            "index": np.tile(index, n_s).astype(np.int16),
            "x": body_x.ravel(),
            "z": np.full(body_x.size, BODY_HEIGHT),
            "normal_force": np.zeros(body_x.size),
        }
    )
    manifest = {
        "status": "ok",
        "config": config(n_legs, (n_ticks - 1) * dt, dt),
        "terrain_layout": [
            {
                "name": "ground",
                "x_start": -0.2,
                "x_end": 2.0,
                "top": 0.0,
                "thickness": 0.01,
                "present": True,
            }
        ],
    }
    return RunTables(
        run_dir=Path("."),
        manifest=manifest,
        summary={"status": "ok"},
        legs=legs,
        body=body,
        events=events,
        terrain_events=pd.DataFrame(columns=["t", "event", "piece", "x_start", "x_end"]),
        missing=(),
    )


def standing(n_legs: int = 20, n_ticks: int = 501, dt: float = 0.01) -> RunTables:
    """Every leg in stance and contact throughout; the body does not move."""
    shape = (n_ticks, n_legs)
    x_c = np.broadcast_to(-np.arange(n_legs) * SEGMENT, shape)
    return _tables(
        n_legs,
        np.arange(n_ticks) * dt,
        np.zeros(shape, dtype=np.int8),
        np.ones(shape, dtype=bool),
        x_c.copy(),
        np.full(shape, FOOT_RADIUS),
        x_c.copy(),
        dt,
        n_ticks,
        pd.DataFrame(columns=["t", "leg", "from", "to", "rule", "foot_x", "foot_z", "x_l"]),
    )


def with_leg_lifted(tables: RunTables, leg: int) -> RunTables:
    """The same run with ``leg`` held in swing, off the ground, all run long."""
    legs = tables.legs.copy()
    mine = legs["leg"] == leg
    legs.loc[mine, ["phase", "contact", "normal_force"]] = [1, False, 0.0]
    legs.loc[mine, "foot_z"] = 2e-3
    events = tables.events[tables.events["leg"] != leg].reset_index(drop=True)
    return _replace(tables, legs=legs, events=events)


def with_leg_lost(tables: RunTables, leg: int) -> RunTables:
    """The same run with ``leg`` lost from the start: lifted (phase 1), no contact, no
    load, no events."""
    legs = tables.legs.copy()
    lost = legs["leg"] == leg
    legs["lost"] = lost
    legs.loc[lost, ["phase", "contact", "normal_force"]] = [1, False, 0.0]
    return _replace(tables, legs=legs, events=tables.events[tables.events["leg"] != leg])


def truncated(tables: RunTables, t_stop: float, status: str = "diverged") -> RunTables:
    """The same run stopped at t_stop (s) with ``status``: a run that diverged."""
    return _replace(
        tables,
        legs=tables.legs[tables.legs["t"] <= t_stop],
        body=tables.body[tables.body["t"] <= t_stop],
        events=tables.events[tables.events["t"] <= t_stop],
        summary={"status": status, "reason": "synthetic", "t_stop": t_stop},
        manifest={**tables.manifest, "status": status},
    )


def empty(n_legs: int = 20) -> RunTables:
    """A run that recorded nothing."""
    base = wave_gait(n_legs=n_legs, n_ticks=2)
    return _replace(
        base, legs=base.legs.iloc[:0], body=base.body.iloc[:0], events=base.events.iloc[:0]
    )


def _replace(tables: RunTables, **changes) -> RunTables:
    fields = {f: getattr(tables, f) for f in tables.__dataclass_fields__}
    fields.update(changes)
    return RunTables(**fields)


def write_run(tables: RunTables, run_dir: Path) -> Path:
    """Write the tables as a run directory (manifest, Parquet files, summary)."""
    run_dir.mkdir(parents=True, exist_ok=True)
    for name in ("legs", "body", "events", "terrain_events"):
        getattr(tables, name).to_parquet(run_dir / f"{name}.parquet", index=False)
    (run_dir / "manifest.json").write_text(json.dumps(tables.manifest))
    summary = {
        "status": tables.status,
        "reason": tables.summary.get("reason"),
        "t_stop": tables.summary.get("t_stop"),
        **summarize_files(run_dir),
    }
    (run_dir / "summary.json").write_text(json.dumps(summary))
    return run_dir


def disordered(
    tables: RunTables, t_from: float, t_to: float, period: float, seed: int = 0
) -> RunTables:
    """The same run with its legs at independent random phases during [t_from, t_to):
    every event of leg i in [t_from, t_to − period) is delayed by its own uniform
    random whole number of recording steps in [0, period) (the null's model: random,
    independent leg phases), and events in [t_to − period, t_to) are dropped, so that
    from t_to on the gait is the original one again (times in s; ``period`` the step
    period, ``seed`` the draw). Only events.parquet changes: the order parameter
    reads the phase lags of the step cycles, nothing else."""
    dt = tables.config["sim"]["record_dt"]
    rng = np.random.default_rng(seed)
    n = tables.n_legs
    shift = rng.integers(0, int(round(period / dt)), size=n) * dt  # (n_legs,) s
    ev = tables.events.copy()
    t = ev["t"].to_numpy(dtype=float)
    eps = dt / 2
    moved = (t >= t_from - eps) & (t < t_to - period - eps)
    dropped = (t >= t_to - period - eps) & (t < t_to - eps)
    ev.loc[moved, "t"] = np.round((t[moved] + shift[ev["leg"].to_numpy()[moved] - 1]) / dt) * dt
    ev = ev[~dropped].sort_values(["t", "leg"], kind="stable").reset_index(drop=True)
    return _replace(tables, events=ev)
