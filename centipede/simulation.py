"""One run: config → world → loop (sense → control → act → record) → files.

Time line. The robot is placed in its random initial state (`centipede.initial_state`)
and stands for ``sim.settle_time`` with its controller frozen (natural angles held, the
initial natural lengths commanded), so the controller's first decision sees real ground
reaction forces instead of those of a robot dropped from the air. The controller starts
at t = 0; the run records from t = 0 to ``sim.duration``.

Within the run, every ``sim.control_dt`` the loop senses (joint coordinates → world
pose → contact forces), checks for divergence, runs the controller and takes its
commands; every ``sim.record_dt`` it records a sample; between control steps it advances
the physics ``control_dt / physics_dt`` times, integrating the natural angles.

At the end, the recorded files are analysed (`centipede.analysis`): the metrics join
``summary.json`` and their time series go to ``metrics.parquet``.

Outcomes, in ``summary.json`` and ``manifest.json``:
``ok``; ``diverged`` (a check of `centipede.divergence` failed: the run stops, the state
at that instant is recorded, the reason and time are given); ``interrupted`` (SIGINT or
SIGTERM, e.g. a cluster's time limit: files are closed, then the signal is re-raised);
``error`` (an exception: files are closed, the traceback is written, it is re-raised;
also a write error such as a full disk, with its reason); ``invalid_config`` (the
engine's step check failed: raised as a ConfigError). summary.json is written last,
with ``complete: true`` (`centipede.run_dir`).
"""

from __future__ import annotations

import logging
import signal
import time
import traceback
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

import numpy as np

from centipede.analysis import write_metrics
from centipede.baseline import PredeterminedGait
from centipede.config import (
    BaselineConfig,
    ConfigError,
    RobotConfig,
    RunConfig,
    as_dict,
    physics_step,
    validate,
)
from centipede.controller import RULES, ControlOutput, Phase, ReflexController, SensorSnapshot
from centipede.divergence import divergence_reason
from centipede.engine import Engine, UnstableStepError, make_world
from centipede.initial_state import InitialState, clock_initial_state, random_initial_state
from centipede.kinematics import BodyPose
from centipede.leg_loss import LostLegs
from centipede.manifest import UNITS, git_commit, host, now_iso, package_versions, write_json
from centipede.recording import Recorder
from centipede.run_dir import claim, release_space, reserve_space, table_records
from centipede.summary import summarize_files
from terrains import build_terrain
from terrains.model import RESTORE, EventSchedule, Terrain, restored_top

log = logging.getLogger(__name__)

#: Phase.SWING as a plain int (an IntEnum's attribute lookup costs µs per control step).
_SWING = int(Phase.SWING)
#: Samples per recorded batch: with the default 100 Hz, one batch per simulated second.
_BATCH_SAMPLES = 100
_REPO = Path(__file__).resolve().parents[1]


def make_controller(cfg: RunConfig, init: InitialState) -> ReflexController | PredeterminedGait:
    """The control law the config names, starting from ``init``: a clock-driven
    baseline at the initial state's clock, or the reflex law (with whatever mechanisms
    its config leaves on) in its phases, with ``robot.lost_legs`` lost."""
    r = cfg.robot
    lost = LostLegs(r.n_legs, [leg - 1 for leg in r.lost_legs], cfg.controller.lost_front_neighbour)
    if isinstance(cfg.controller, BaselineConfig):
        return PredeterminedGait(
            cfg.controller,
            r.n_legs,
            r.leg_length_min,
            r.leg_length_max,
            lost,
            start=init.clock_start or 0.0,
        )
    return ReflexController(
        cfg.controller, r.n_legs, r.leg_length_min, r.leg_length_max, init.phase, lost
    )


def initial_state(cfg: RunConfig, terrain: Terrain, rng: np.random.Generator) -> InitialState:
    """The run's initial state, drawn from ``rng`` (the run's seed): the paper's random
    state for the reflex law, the clock's own pose for the predetermined gait
    (`centipede.baseline` says why), with ``robot.lost_legs`` retracted."""
    clearance = cfg.sim.initial_clearance
    if isinstance(cfg.controller, BaselineConfig):
        state = clock_initial_state(cfg.robot, cfg.controller, terrain, rng, clearance)
    else:
        state = random_initial_state(cfg.robot, cfg.controller, terrain, rng, clearance)
    return without_lost_legs(state, cfg.robot)


def without_lost_legs(init: InitialState, robot: RobotConfig) -> InitialState:
    """The initial state with ``robot.lost_legs`` already retracted (shortest leg, its
    natural length too) and lifted (P = 1): they settle as they will walk. The random
    draw itself is that of the intact robot, so the working legs start as they would."""
    lost = np.asarray(robot.lost_legs, dtype=np.int64) - 1
    if not lost.size:
        return init
    phase, length, leg = init.phase.copy(), init.natural_length.copy(), init.pose.leg.copy()
    phase[lost] = Phase.SWING
    length[lost] = leg[lost] = robot.leg_length_min
    pose = replace(init.pose, leg=leg)
    return replace(init, phase=phase, natural_length=length, pose=pose)


class RunInterrupted(BaseException):
    """SIGTERM arrived during a run (a BaseException, like KeyboardInterrupt: a grid job
    that is told to stop must stop, not be counted as a failed job and go on)."""


def _raise_interrupted(signum: int, frame: object) -> None:
    raise RunInterrupted(f"received signal {signal.Signals(signum).name}")


def run(cfg: RunConfig, out_dir: Path) -> dict[str, Any]:
    """Simulate one run into ``out_dir``; return its summary (also in summary.json).

    The config is validated here (the door for programmatic use as well as the CLI).
    The directory is claimed for the whole run (`centipede.run_dir.claim`: a second
    writer gets RunDirBusy) and the summary.json of an earlier attempt is removed first,
    so the completion marker only ever describes this attempt.
    """
    validate(cfg)
    with claim(out_dir):
        (out_dir / "summary.json").unlink(missing_ok=True)
        reserve_space(out_dir)
        try:
            return _run_claimed(cfg, out_dir)
        finally:
            release_space(out_dir)


def _run_claimed(cfg: RunConfig, out_dir: Path) -> dict[str, Any]:
    out_dir.mkdir(parents=True, exist_ok=True)
    manifest: dict[str, Any] = {
        "status": "running",
        "config": as_dict(cfg),
        "seed": cfg.seed,
        "packages": package_versions(),
        "git": git_commit(_REPO),
        "host": host(),
        "units": UNITS,
        "wall_clock_start": now_iso(),
    }
    terrain = build_terrain(cfg.terrain, cfg.seed)
    manifest["terrain_layout"] = terrain.layout()
    gx, gz = terrain.gravity(cfg.sim.gravity)
    manifest["frame"] = {
        "name": "slope" if terrain.slope else "level",
        "slope": terrain.slope,
        "gravity": [gx, 0.0, gz],
        "note": "x along the ground (uphill for slope > 0), z its normal; every recorded "
        "position, height and force is in this frame",
    }
    manifest["terrain_events"] = [asdict(e) for e in terrain.events]
    write_json(out_dir / "manifest.json", manifest)

    previous_handler = None
    try:
        previous_handler = signal.signal(signal.SIGTERM, _raise_interrupted)
    except ValueError:  # not the main thread (e.g. some launchers): leave signals alone
        pass
    wall_start = time.perf_counter()
    outcome: dict[str, Any] = {"status": "error", "reason": None, "t_stop": None}
    recorder = None
    world = None
    try:
        rng = np.random.default_rng(cfg.seed)
        init = initial_state(cfg, terrain, rng)
        world = make_world(cfg, terrain, out_dir)
        for leg in cfg.robot.lost_legs:
            world.lose_leg(leg - 1)
        world.set_pose(init.pose, init.pose.hip, init.natural_length)
        manifest["spectral_radius_of_step"] = world.check_step_stable()
        manifest["physics_engine_parameters"] = world.engine_parameters()
        write_json(out_dir / "manifest.json", manifest)
        recorder = Recorder(out_dir, cfg.robot.n_legs, _BATCH_SAMPLES)
        sim = Simulation(cfg, world, recorder, init, terrain)
        manifest["leg_losses"] = sim.leg_losses  # filled as the run loses legs
        loop_wall = sim.run()
        outcome.update(sim.outcome)
        outcome["real_time_factor"] = sim.simulated / loop_wall if loop_wall > 0 else None
    except (KeyboardInterrupt, RunInterrupted) as exc:
        outcome.update(status="interrupted", reason=str(exc) or type(exc).__name__)
        raise
    except UnstableStepError as exc:  # the engine's part of the door: a refusal, not a crash
        refusal = ConfigError(
            *physics_step(cfg),
            f"a step the springs are stable at with these robot.* constants ({exc})",
        )
        outcome.update(status="invalid_config", reason=str(refusal))
        raise refusal from exc
    except BaseException as exc:
        outcome.update(
            status="error", reason=f"{type(exc).__name__}: {exc}", traceback=traceback.format_exc()
        )
        raise
    finally:
        if world is not None:
            world.close()
        recorded = recorder is not None and _close_recorder(recorder, outcome)
        if previous_handler is not None:
            signal.signal(signal.SIGTERM, previous_handler)
        summary = _finish(out_dir, manifest, outcome, time.perf_counter() - wall_start, recorded)
    if recorder is not None and not recorded:  # the loop ended, its tables did not
        raise OSError(outcome["reason"])
    return summary


def _close_recorder(recorder: Recorder, outcome: dict[str, Any]) -> bool:
    """Finalise the tables; on a write error (disk full, a read-only or vanished
    directory) record it as the run's error and return False."""
    try:
        recorder.close()
    except OSError as exc:
        log.error("could not write the recorded tables: %s", exc)
        before = (
            f" (before it: {outcome['status']}: {outcome['reason']})"
            if outcome.get("reason") and outcome["status"] != "error"
            else ""
        )
        outcome.update(
            status="error",
            reason=f"could not write the recorded tables: {type(exc).__name__}: {exc}{before}",
        )
        return False
    return True


def _finish(
    out_dir: Path, manifest: dict[str, Any], outcome: dict[str, Any], wall: float, recorded: bool
) -> dict[str, Any]:
    """Write the final state: metrics, the manifest, and last, atomically, summary.json
    with ``complete: true`` (the one marker of a finished directory; a run stopped
    before it is not finished, `centipede.run_dir.run_state`). A write error here
    still leaves whatever small record can be written, with status "error"."""
    if outcome["status"] == "error":  # perhaps a full disk: room for the files that say so
        release_space(out_dir)
    try:
        return _write_final_state(out_dir, manifest, outcome, wall, recorded)
    except OSError as exc:
        reason = f"could not write the run's final state: {type(exc).__name__}: {exc}"
        if outcome.get("reason"):
            reason += f" (the run: {outcome['status']}: {outcome['reason']})"
        log.error("%s", reason)
        outcome.update(status="error", reason=reason)
        release_space(out_dir)
        for name, data in (
            ("manifest.json", {**manifest, "status": "error", "reason": reason}),
            ("summary.json", {"status": "error", "reason": reason, "complete": True}),
        ):
            try:
                write_json(out_dir / name, data)
            except OSError:
                log.error("could not write %s either", out_dir / name)
        raise


def _write_final_state(
    out_dir: Path, manifest: dict[str, Any], outcome: dict[str, Any], wall: float, recorded: bool
) -> dict[str, Any]:
    summary: dict[str, Any] = {
        "status": outcome["status"],
        "reason": outcome["reason"],
        "t_stop": outcome["t_stop"],
        "complete": False,
    }
    if recorded:
        summary.update(summarize_files(out_dir))
    summary["terrain_events_pending"] = outcome.get("terrain_events_pending", [])
    summary["wall_time"] = wall
    summary["real_time_factor"] = outcome.get("real_time_factor")
    if "traceback" in outcome:
        summary["traceback"] = outcome["traceback"]
    write_json(out_dir / "summary.json", summary)
    if recorded:
        try:
            summary.update(write_metrics(out_dir))
        except OSError:  # a write error (disk full): `_finish` records it
            raise
        except Exception as exc:  # the run's own files stay complete either way
            log.exception("analysis of %s failed", out_dir)
            summary["metric_warnings"] = [f"analysis failed: {type(exc).__name__}: {exc}"]
    manifest.update(status=outcome["status"], reason=outcome["reason"], wall_clock_end=now_iso())
    write_json(out_dir / "manifest.json", manifest)
    summary.update(complete=True, tables=table_records(out_dir))
    write_json(out_dir / "summary.json", summary)
    return summary


class Simulation:
    """The stepping loop of one run: a world, its controller and actuators, a recorder.

    `run` does the whole time line; `settle`, `control_step` and `physics` are its
    parts, public so tests can step a walking robot and probe the engine in between.
    """

    def __init__(
        self,
        cfg: RunConfig,
        world: Engine,
        recorder: Recorder,
        init: InitialState,
        terrain: Terrain,
    ) -> None:
        self.cfg, self.world, self.recorder = cfg, world, recorder
        s, dt = cfg.sim, cfg.engine.physics_dt
        self.physics_dt = dt
        self.steps_per_control = round(s.control_dt / dt)
        self.controls_per_record = round(s.record_dt / s.control_dt)
        self.n_control = int(round(s.duration / s.control_dt))
        self.settle_steps = int(round(s.settle_time / dt))
        #: The commands of the last control step (recorded with each sample); before
        #: the controller's first step, the initial state's lengths and no rotation.
        self.cmd_angular_velocity = np.zeros(cfg.robot.n_legs)
        self.cmd_length = init.natural_length.astype(float).copy()
        self.controller = make_controller(cfg, init)
        self.terrain = terrain
        self.schedule = EventSchedule(terrain.events)
        #: Wait flags X of the last control step (which legs rest, for the terrain).
        self.waiting = np.zeros(cfg.robot.n_legs, dtype=bool)
        self.outcome: dict[str, Any] = {"status": "ok", "reason": None, "t_stop": None}
        self.simulated = 0.0
        #: Legs lost, in the order they were: {"leg": 1-based, "t": s, None for lost
        #: from the start} (the manifest's ``leg_losses``).
        self.leg_losses: list[dict[str, Any]] = [
            {"leg": leg, "t": None} for leg in cfg.robot.lost_legs
        ]
        #: Leg-loss events not fired yet, soonest first: (t s, leg 1-based).
        self._losses_due = sorted((e.t, e.leg) for e in cfg.robot.leg_loss_events)
        #: Which legs are lost now (n,) bool, as recorded with each sample.
        self.lost = np.zeros(cfg.robot.n_legs, dtype=bool)
        self.lost[[leg - 1 for leg in cfg.robot.lost_legs]] = True

    def physics(self, steps: int) -> None:
        """Advance the physics by ``steps`` steps with the current commands (the engine
        integrates the natural angles in between)."""
        self.world.advance(steps)
        self.simulated += steps * self.physics_dt

    def run(self) -> float:
        """Settle, then run the controller to the end or to a divergence. Returns the
        wall time spent stepping (s)."""
        start = time.perf_counter()
        self.physics(self.settle_steps)
        progress_every = max(1, self.n_control // 10)
        for k in range(self.n_control + 1):
            t = k * self.cfg.sim.control_dt
            if not self.control_step(k, t):
                break
            if k == self.n_control:
                break
            if k and k % progress_every == 0:
                log.info(
                    "t = %.2f / %.2f s simulated (%.0f%%), %.2f× real time",
                    t,
                    self.cfg.sim.duration,
                    100 * k / self.n_control,
                    self.simulated / (time.perf_counter() - start),
                )
            self.physics(self.steps_per_control)
        self.outcome["terrain_events_pending"] = [
            asdict(self.terrain.events[i]) for i in self.schedule.pending()
        ]
        if self.outcome["terrain_events_pending"]:
            log.warning(
                "terrain events that never fired: %s", self.outcome["terrain_events_pending"]
            )
        return time.perf_counter() - start

    def _terrain_events(self, t: float, pose: BodyPose) -> None:
        for i in self.schedule.due(t, float(pose.r_t[0, 0])):
            event = self.terrain.events[i]
            piece = self.terrain.piece(event.piece)
            if event.action == RESTORE:
                top = restored_top(
                    piece,
                    event,
                    pose.r_l,
                    self.waiting,
                    self.cfg.robot.foot_radius,
                    np.vstack([pose.r_t, pose.r_c]),
                    self.cfg.robot.body_radius,
                )
                self.world.restore_piece(piece.name, top)
            else:
                top = piece.top
                self.world.remove_piece(piece.name)
            self.recorder.terrain_event(
                t, event.action, piece.name, piece.x_start, piece.x_end, top
            )
            log.info(
                "t = %.3f s: terrain event %s %s [%.4f, %.4f] m, top %.5f m",
                t,
                event.action,
                piece.name,
                piece.x_start,
                piece.x_end,
                top,
            )

    def _leg_losses(self, t: float) -> None:
        """Lose every leg whose event is due (t ≥ its time, within a nanosecond of
        rounding) in the engine and in the controller."""
        due = []
        while self._losses_due and self._losses_due[0][0] <= t + 1e-9:
            due.append(self._losses_due.pop(0)[1] - 1)
        if not due:
            return
        for leg in due:
            self.world.lose_leg(leg)
            self.leg_losses.append({"leg": leg + 1, "t": t})
            log.info("t = %.3f s: leg %d lost", t, leg + 1)
        self.lost[due] = True
        self.controller.lost.lose(due)

    def control_step(self, k: int, t: float) -> bool:
        """Sense, check, fire due terrain and leg-loss events, control and record at
        control step k (time t). False once the run has diverged."""
        cfg, world = self.cfg, self.world
        q, qd = world.joint_state()
        pose = world.pose()
        self._terrain_events(t, pose)
        self._leg_losses(t)
        contacts = world.contacts(pose)
        reason = world.engine_warning() or divergence_reason(
            q, qd, pose, contacts, cfg.robot, cfg.sim, world.deepest_contact
        )
        snapshot = SensorSnapshot(
            x_l=pose.x_l, normal_force=contacts.foot, r_c=pose.r_c, r_l=pose.r_l, t=t
        )
        if reason is None:
            out = self.controller.step(snapshot)
            self.waiting = out.wait & (out.phase == _SWING)
            world.command(out.angular_velocity, out.length, out.natural_angle)
            self.cmd_angular_velocity, self.cmd_length = out.angular_velocity, out.length
            self._record_events(t, out, pose)
        else:
            out = None
        if reason is not None or k % self.controls_per_record == 0:
            self._record_sample(t, snapshot, out, q, pose, contacts)
        if reason is not None:
            self.outcome.update(status="diverged", reason=reason, t_stop=t)
            log.warning("run diverged at t = %.4f s: %s", t, reason)
            return False
        return True

    def _record_events(self, t: float, out: ControlOutput, pose: Any) -> None:
        tr = out.transitions
        if tr.leg.size == 0:
            return
        self.recorder.event_rows(
            {
                "t": np.full(tr.leg.size, t),
                "leg": tr.leg + 1,
                "from": tr.from_phase,
                "to": tr.to_phase,
                "rule": np.array([RULES[r] for r in tr.rule], dtype=object),
                "foot_x": pose.r_l[tr.leg, 0],
                "foot_z": pose.r_l[tr.leg, 1],
                "x_l": pose.x_l[tr.leg],
            }
        )

    def _record_sample(
        self,
        t: float,
        s: SensorSnapshot,
        out: ControlOutput | None,
        q: Any,
        pose: Any,
        contacts: Any,
    ) -> None:
        n_contact = self.cfg.controller.n_contact
        phase = out.phase if out is not None else self.controller.phase
        wait = out.wait if out is not None else np.zeros(self.cfg.robot.n_legs, dtype=bool)
        body = np.empty((2 * self.cfg.robot.n_legs + 1, 2))
        body[0::2] = pose.r_t
        body[1::2] = pose.r_c
        self.recorder.sample(
            t,
            {
                "phase": phase,
                "wait": wait,
                "foot_x": s.r_l[:, 0],
                "foot_z": s.r_l[:, 1],
                "x_l": s.x_l,
                "normal_force": s.normal_force,
                "contact": s.normal_force > n_contact,
                "lost": self.lost,
                "cmd_angular_velocity": self.cmd_angular_velocity,
                "cmd_length": self.cmd_length,
                "natural_angle": self.world.natural_angle(),
                "leg_angle": q.hip,
                "leg_length": q.leg,
            },
            body,
            contacts.body,
        )
