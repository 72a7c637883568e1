"""The paper's Section 4 on flat ground: from random initial states, 20 legs, 20 s.

What the paper reports, and the bounds we hold it to (measured on seeds 0–2 when this
test was written: speed 48.7 mm/s, minimum 4 legs in contact, ≈ 6 on average, windowed
wave number 4.2–4.8, median step period ≈ 0.36 s, ≥ 99.8 % retrograde lags, 42–44 B2
after 5 s, swing feet 0.7 mm above the stance feet at mid-stroke):

- it walks forward: after the transient the mean speed exceeds half of V_stance·L̄
  (40 mm/s, the speed of a body pushed by legs turning at V_stance with feet ≈ L̄ below
  it): a robot that slips or shuffles would not reach it;
- it never drops below 3 legs in contact and its body never touches the ground: three
  supports are the fewest that keep both ends and the middle of the flexible body up
  (any unsupported stretch longer than a third of the body, 27 mm, sags on its
  1e-3 N·m/rad pitch springs by ≳ 4 mm, half the body's height);
- rules B1 (contact lost) and B2 (contact gained) both act, after the transient too;
- a steady gait emerges: over 3 s windows from t = 5 s, the wave number and the median
  step period stay within ±10 % of their means (the measured spread is ≤ ±7.5 %);
- the swing waves travel from head to tail: at least 90 % of the neighbour phase lags
  lie in (0, ½) (see `centipede.analysis.gait`);
- the swing foot clears the stance line at mid-stroke (MODEL.md §5, sign of β): swing
  feet with |x_L| < 0.5 mm sit on average more than 0.1 mm (β/15) above the stance
  feet there, and at least 90 % of them are off the ground.
"""

import numpy as np
import pandas as pd
import pytest

from centipede.analysis.gait import step_cycles, wave_number_from_lags
from centipede.simulation import run
from conftest import compose_config

T_STEADY = 5.0
WINDOW = 3.0


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_flat_ground_gait_of_section_4(seed, tmp_path):
    cfg = compose_config(f"seed={seed}", "sim.duration=20")
    summary = run(cfg, tmp_path)
    assert summary["status"] == "ok", summary["reason"]
    legs = pd.read_parquet(tmp_path / "legs.parquet")
    body = pd.read_parquet(tmp_path / "body.parquet")
    events = pd.read_parquet(tmp_path / "events.parquet")
    n = cfg.robot.n_legs
    c = cfg.controller

    centroid = body[body["point"] == "C"].groupby("t")["x"].mean()
    late = centroid[centroid.index >= T_STEADY]
    speed = (late.iloc[-1] - late.iloc[0]) / (late.index[-1] - late.index[0])
    assert speed > 0.5 * c.v_stance * c.l_bar

    in_contact = legs.groupby("t")["contact"].sum()
    assert in_contact.min() >= 3
    assert summary["min_legs_in_contact"] == in_contact.min()
    assert (body["normal_force"] == 0.0).all(), "the body touched the ground"

    rules_late = events.loc[events["t"] >= T_STEADY, "rule"].value_counts()
    assert rules_late.get("B1", 0) >= 10 and rules_late.get("B2", 0) >= 10

    windows = np.arange(T_STEADY, cfg.sim.duration - WINDOW + 1e-9, WINDOW)
    waves, periods = [], []
    for start in windows:
        cycles = step_cycles(events, n, start, start + WINDOW)
        waves.append(wave_number_from_lags(cycles, n))
        periods.append(cycles["period"].median())
    waves, periods = np.array(waves), np.array(periods)
    assert np.all(np.isfinite(waves))
    assert np.max(np.abs(waves / waves.mean() - 1.0)) < 0.10
    assert np.max(np.abs(periods / periods.mean() - 1.0)) < 0.10

    lags = step_cycles(events, n, T_STEADY)["lag"].dropna()
    assert ((lags > 0.0) & (lags < 0.5)).mean() >= 0.90
    assert waves.mean() >= 1.0

    mid = legs[legs["x_l"].abs() < 0.5e-3]
    swing = mid[(mid["phase"] == 1) & ~mid["wait"]]
    stance = mid[mid["phase"] == 0]
    assert swing["foot_z"].mean() - stance["foot_z"].mean() > 0.1e-3
    assert (~swing["contact"]).mean() >= 0.90
