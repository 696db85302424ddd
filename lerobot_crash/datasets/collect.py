"""``lerobot-crash collect``: Algorithm 1 in the simulator, faster than real time, written directly
as the crash dataset.

The work is one unit per world (the paper's N_env_trial crashes there). Worker processes take units
in parallel; each flies take-off after take-off in its world until the unit's crashes are collected.
Every finished trajectory is staged on disk at once (an atomic rename), and every ``SEGMENT``
trajectories become a small LeRobotDataset (built aside, then renamed into place), so a Ctrl-C or a
killed worker loses at most the trajectory in flight and the same command continues where it
stopped. At the end LeRobot's own ``aggregate_datasets`` merges the segments into ``--out``.

Layout while collecting::

    OUT/.collect/config.json               the run's settings (a rerun must match them)
    OUT/.collect/<world>/staged/*.npz      finished trajectories not yet in a segment
    OUT/.collect/<world>/segment-0000/     a LeRobotDataset of up to SEGMENT trajectories
    OUT/.collect/<world>/dropped.jsonl     trajectories too short to split (counted, not kept)
"""

from __future__ import annotations

import dataclasses
import json
import multiprocessing as mp
import os
import queue
import shutil
import signal
import sys
import time
import traceback
from collections.abc import Callable, Iterator
from typing import Protocol
from dataclasses import dataclass, field
from pathlib import Path

import draccus
import numpy as np

from lerobot_crash.datasets.algorithm1 import Algorithm1, Algorithm1Config, Phase
from lerobot_crash.datasets.labels import LabelingConfig, label_trajectory
from lerobot_crash.datasets.localizer import DeadReckoning, ExternalPose
from lerobot_crash.datasets.writer import DEFAULT_VCODEC, CrashDatasetWriter, Trajectory, quiet_video_logs

WORKDIR = ".collect"
# Trajectories per committed segment: few enough that staging stays small (about 1 MB each at
# 128 x 72), many enough that the final merge has few datasets to aggregate.
SEGMENT = 50
LOCALIZERS = ("dead_reckoning", "motion_capture")
PLACEMENTS = ("random", "start_poses")


@dataclass
class CollectConfig:
    # The crash dataset's root (created; a rerun with the same settings continues it).
    out: Path | None = None
    # Crashes (kept trajectories, one episode each) in the whole collection, over all worlds.
    crashes: int = 300
    # "train" (the 20 training worlds), "test", "all", or comma-separated world names / floor-plan files.
    worlds: str = "train"
    # Crashes per world before moving on (the paper's N_env_trial); default: crashes / worlds.
    crashes_per_world: int | None = None
    # Worker processes (one world at a time each).
    workers: int = 2
    # Frames per second of the dataset, also the control rate: at 1 m/s a frame every 10 cm.
    fps: int = 10
    # Where each flight takes off: "random", anywhere in the building at least `placement_clearance_m`
    # from everything (the paper: "the drone is first placed randomly"), so that the positive frames
    # are seen from all over it; or "start_poses", one of the world's five start poses.
    placement: str = "random"
    # Clearance (m) of a random take-off place: the hull's half-diagonal (0.34 m) with room to turn.
    placement_clearance_m: float = 0.75
    # Seed of the random directions, start places and sensor noise.
    seed: int = 0
    # "I/N": collect only the I-th of N parts of the worlds (0-based), e.g. one per machine.
    shard: str = "0/1"
    # Front-camera image size (16:9); small by default for speed, 640 x 360 like the drone.
    image_width: int = 128
    image_height: int = 72
    # Where Algorithm 1 thinks it is: "dead_reckoning" (the drone's odometry, default) or
    # "motion_capture" (the simulator's true pose, as PTAM or a motion-capture room would give).
    localizer: str = "dead_reckoning"
    # A trained crash_classifier (a saved checkpoint) to fly instead of straight lines: the paper's
    # hard-negative mining.
    policy: str | None = None
    # Dataset name written into meta/info.json (the Hub repo id is chosen at push time).
    repo_id: str = "local/crash_indoor"
    # Video codec (LeRobot's default: AV1).
    vcodec: str = DEFAULT_VCODEC
    labeling: LabelingConfig = field(default_factory=LabelingConfig)
    flight: Algorithm1Config = field(default_factory=Algorithm1Config)

    def __post_init__(self):
        if self.crashes < 1:
            raise ValueError(f"--crashes must be at least 1, got {self.crashes}")
        if self.workers < 1:
            raise ValueError(f"--workers must be at least 1, got {self.workers}")
        if not 1 <= self.fps <= 60:
            raise ValueError(f"--fps must be between 1 and 60, got {self.fps}")
        if self.placement not in PLACEMENTS:
            raise ValueError(f"--placement must be one of {', '.join(PLACEMENTS)}, got {self.placement!r}")
        from lerobot_crash.envs.sim.clearance import HULL_CLEARANCE_M

        if self.placement_clearance_m < HULL_CLEARANCE_M:
            raise ValueError(f"--placement_clearance_m {self.placement_clearance_m} must be at least the hull's "
                             f"half-diagonal, {HULL_CLEARANCE_M} m, or the drone takes off touching something")
        if self.localizer not in LOCALIZERS:
            raise ValueError(f"--localizer must be one of {', '.join(LOCALIZERS)}, got {self.localizer!r}")
        if self.crashes_per_world is not None and self.crashes_per_world < 1:
            raise ValueError(f"--crashes_per_world must be at least 1, got {self.crashes_per_world}")
        parse_shard(self.shard)
        if self.policy is not None and not (Path(self.policy) / "config.json").is_file():
            raise ValueError(f"--policy {self.policy}: no config.json there; give a saved checkpoint "
                             "(lerobot-train writes OUTPUT/checkpoints/last/pretrained_model)")


class CollectError(RuntimeError):
    """Collection cannot go on; the message says why and what to do."""


def parse_shard(shard: str) -> tuple[int, int]:
    try:
        index, count = (int(v) for v in shard.split("/"))
    except ValueError:
        raise ValueError(f"--shard must look like I/N (e.g. 0/2), got {shard!r}") from None
    if count < 1 or not 0 <= index < count:
        raise ValueError(f"--shard {shard}: need 0 <= I < N")
    return index, count


def resolve_worlds(spec: str) -> list[str]:
    """The worlds of ``--worlds``: built-in names and floor-plan files, each checked to load."""
    from lerobot_crash.envs.sim import load_world, world_names

    if spec in ("train", "test"):
        return list(world_names(spec))
    if spec == "all":
        return list(world_names())
    worlds = [name.strip() for name in spec.split(",") if name.strip()]
    if not worlds:
        raise ValueError("--worlds is empty: use train, test, all or world names")
    for world in worlds:
        load_world(world)  # a clear error for a name that is not a world
    return worlds


def world_name(world: str) -> str:
    """The name a world goes by in the dataset: its floor plan's name (a file's, too)."""
    from lerobot_crash.envs.sim import load_world

    return load_world(world).name


@dataclass(frozen=True)
class Unit:
    index: int  # the world's position in the collection's world list
    world: str  # as given: a built-in name or a floor-plan file
    world_name: str  # its floor plan's name, as the dataset records it
    quota: int

    @property
    def name(self) -> str:
        return f"{self.index:02d}-{self.world_name}"


def plan_units(cfg: CollectConfig, worlds: list[str]) -> list[Unit]:
    """This shard's units: each world's crash quota, the collection's total split over the worlds."""
    if cfg.crashes_per_world is not None:
        quotas = [cfg.crashes_per_world] * len(worlds)
    else:
        base, extra = divmod(cfg.crashes, len(worlds))
        quotas = [base + (i < extra) for i in range(len(worlds))]
    index, count = parse_shard(cfg.shard)
    if count > len(worlds):
        raise ValueError(f"--shard {cfg.shard}: only {len(worlds)} worlds to share among {count} shards")
    return [Unit(i, w, world_name(w), q) for i, (w, q) in enumerate(zip(worlds, quotas))
            if q > 0 and i % count == index]


# -- flying ---------------------------------------------------------------------------------------


class Pilot(Protocol):
    """Flies the runs instead of straight lines: (image, state) -> action, reset before each run."""

    def reset(self) -> None: ...

    def __call__(self, image: np.ndarray, state: np.ndarray) -> np.ndarray: ...


def fly(sim, alg: Algorithm1, fps: int, world: str, pilot: Pilot | None = None) -> Iterator[Trajectory]:
    """One flight in the simulator under Algorithm 1, from the current (landed) pose until the drone
    cannot recover: yields each trajectory at its collision. Renders only the frames it keeps (the
    straight runs), which is what makes collection faster than real time. With ``pilot`` (a trained
    policy), the policy flies the runs instead of straight lines."""
    dt = 1.0 / fps
    state = sim.observation_state()
    images, states, actions = [], [], []
    distance, last_trajectory_s, contact = 0.0, sim.time_s, None
    while True:
        action, phase = alg.step(state, dt)
        if phase is Phase.DONE:
            return
        if phase in (Phase.STRAIGHT, Phase.COLLIDED):
            image = sim.render()
            if pilot is not None and phase is Phase.STRAIGHT:
                if not images:
                    pilot.reset()
                action = np.asarray(pilot(image, state), dtype=np.float32)
            images.append(image)
            states.append(state)
            actions.append(action)
        else:
            images, states, actions, distance = [], [], [], 0.0
        if phase is Phase.COLLIDED:
            yield Trajectory(np.stack(images), np.stack(states), np.stack(actions), world,
                             contact.surface if contact is not None else "unknown", distance,
                             sim.time_s - last_trajectory_s)
            last_trajectory_s = sim.time_s
            images, states, actions, distance = [], [], [], 0.0
        info = sim.step(action, dt)
        if phase is Phase.STRAIGHT:
            distance += info.distance_m
        contact = info.collision
        state = sim.observation_state()


# -- one unit (a world), in a worker process ----------------------------------------------------


class UnitState:
    """What is on disk for one unit: committed segments, staged trajectories, dropped ones."""

    def __init__(self, unit_dir: Path):
        self.dir = unit_dir
        (unit_dir / "staged").mkdir(parents=True, exist_ok=True)
        for leftover in unit_dir.glob("segment-*.tmp"):
            shutil.rmtree(leftover)  # a segment that was being built when the run stopped
        for leftover in (unit_dir / "staged").glob("*.tmp.npz"):
            leftover.unlink()
        self.segments = sorted(p for p in unit_dir.glob("segment-*") if (p / "segment.json").is_file())
        committed = set()
        flights = [-1]
        for seg in self.segments:
            info = json.loads((seg / "segment.json").read_text())
            committed.update(info["trajectories"])
            flights.append(info["last_flight"])
        for path in (unit_dir / "staged").glob("*.npz"):
            if path.stem in committed:
                path.unlink()  # committed just before the run stopped
        self.staged = sorted((unit_dir / "staged").glob("*.npz"))
        self.dropped = 0
        dropped_log = unit_dir / "dropped.jsonl"
        if dropped_log.is_file():
            for line in dropped_log.read_text().splitlines():
                if line.strip():
                    self.dropped += 1
                    flights.append(json.loads(line)["flight"])
        flights += [int(p.stem.split("-")[1]) for p in self.staged]
        self.next_flight = max(flights) + 1
        self.committed = sum(json.loads((s / "segment.json").read_text())["count"] for s in self.segments)

    @property
    def kept(self) -> int:
        return self.committed + len(self.staged)


def _stage(unit_dir: Path, trajectory: Trajectory, flight: int, k: int) -> None:
    name = f"traj-{flight:05d}-{k:04d}"
    tmp = unit_dir / "staged" / f"{name}.tmp.npz"
    np.savez(tmp, images=trajectory.images, states=trajectory.states, actions=trajectory.actions,
             meta=json.dumps({"world": trajectory.world, "surface": trajectory.surface,
                              "distance_m": trajectory.distance_m, "flight_s": trajectory.flight_s}))
    os.replace(tmp, unit_dir / "staged" / f"{name}.npz")


def _unstage(path: Path) -> Trajectory:
    with np.load(path) as z:
        meta = json.loads(str(z["meta"]))
        return Trajectory(z["images"], z["states"], z["actions"], meta["world"], meta["surface"],
                          meta["distance_m"], meta["flight_s"])


def _commit(cfg: CollectConfig, state: UnitState, labeling: dict) -> None:
    """The staged trajectories become the next segment (a LeRobotDataset), atomically."""
    if not state.staged:
        return
    number = len(state.segments)
    tmp = state.dir / f"segment-{number:04d}.tmp"
    writer = CrashDatasetWriter(tmp, cfg.repo_id, cfg.fps, cfg.image_height, cfg.image_width, labeling, cfg.vcodec)
    for path in state.staged:
        writer.add(_unstage(path))
    writer.finalize()
    (tmp / "segment.json").write_text(json.dumps({
        "trajectories": [p.stem for p in state.staged], "count": writer.num_episodes,
        "last_flight": max(int(p.stem.split("-")[1]) for p in state.staged)}))
    final = state.dir / f"segment-{number:04d}"
    os.replace(tmp, final)
    for path in state.staged:
        path.unlink()
    state.segments.append(final)
    state.committed += writer.num_episodes
    state.staged = []


def _flight_rng(cfg: CollectConfig, unit: Unit, flight: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([cfg.seed, unit.index, flight]))


def _make_pilot(cfg: CollectConfig) -> Pilot | None:
    if cfg.policy is None:
        return None
    from lerobot_crash.datasets.mining import PolicyPilot

    return PolicyPilot(cfg.policy)


def collect_unit(cfg: CollectConfig, unit: Unit, workdir: Path, labeling: dict,
                 report: Callable[[str], None]) -> None:
    """Fly in ``unit.world`` until its quota of kept trajectories is on disk."""
    from lerobot_crash.envs.sim import SimConfig, Simulator, StartPose, load_world
    from lerobot_crash.envs.sim.clearance import ClearanceGrid

    state = UnitState(workdir / unit.name)
    if state.kept >= unit.quota:
        _commit(cfg, state, labeling)
        return
    plan = load_world(unit.world)
    sim = Simulator(plan, SimConfig(image_width=cfg.image_width, image_height=cfg.image_height, seed=cfg.seed))
    grid = ClearanceGrid(plan) if cfg.placement == "random" else None
    pilot = _make_pilot(cfg)
    n_pos, n_neg = labeling["n_positive"], labeling["n_negative"]
    flight_cfg = cfg.flight if pilot is None else dataclasses.replace(cfg.flight, max_straight_s=240.0)
    flight = state.next_flight
    try:
        while state.kept < unit.quota:
            rng = _flight_rng(cfg, unit, flight)
            at = (tuple(grid.random_places(rng, 1, cfg.placement_clearance_m)[0]) if grid is not None
                  else plan.start_poses[int(rng.integers(len(plan.start_poses)))].at)
            sim.reset(StartPose(at, float(rng.uniform(-180, 180))), airborne=False,
                      seed=int(rng.integers(2**31)))
            sim.take_off()
            localizer = (ExternalPose(lambda: (*sim.state().position[:2], sim.state().yaw))
                         if cfg.localizer == "motion_capture" else DeadReckoning())
            alg = Algorithm1(flight_cfg, cfg.labeling, localizer, seed=int(rng.integers(2**31)))
            for k, trajectory in enumerate(fly(sim, alg, cfg.fps, plan.name, pilot)):
                if label_trajectory(len(trajectory), n_pos, n_neg) is None:
                    with open(state.dir / "dropped.jsonl", "a") as log:
                        log.write(json.dumps({"flight": flight, "frames": len(trajectory)}) + "\n")
                    state.dropped += 1
                    report("dropped")
                    continue
                _stage(state.dir, trajectory, flight, k)
                state.staged.append(state.dir / "staged" / f"traj-{flight:05d}-{k:04d}.npz")
                report("crash")
                if len(state.staged) >= SEGMENT:
                    _commit(cfg, state, labeling)
                if state.kept >= unit.quota:
                    break
            report(f"flight {sim.time_s:.3f}")
            flight += 1
        _commit(cfg, state, labeling)
    finally:
        sim.close()


def _worker(cfg: CollectConfig, workdir: Path, labeling: dict, tasks, events) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the main process decides what a Ctrl-C does
    quiet_video_logs()
    while True:
        try:
            unit = tasks.get_nowait()
        except queue.Empty:
            return
        try:
            collect_unit(cfg, unit, workdir, labeling, lambda what, u=unit: events.put((u.name, what)))
            events.put((unit.name, "done"))
        except Exception:
            events.put((unit.name, "error " + traceback.format_exc()))
            return


# -- the whole collection -------------------------------------------------------------------------


def _settings(cfg: CollectConfig) -> dict:
    """What must not change between a run and its continuation (``workers`` may)."""
    d = draccus.encode(cfg)
    d.pop("workers")
    d["out"] = str(cfg.out)
    return d


def _prepare(cfg: CollectConfig) -> Path:
    out = Path(cfg.out)
    workdir = out / WORKDIR
    if workdir.is_dir():
        saved = json.loads((workdir / "config.json").read_text())
        now = _settings(cfg)
        changed = sorted(k for k in set(saved) | set(now) if saved.get(k) != now.get(k))
        if changed:
            raise CollectError(
                f"{out} holds an unfinished collection with other settings ({', '.join(changed)}): "
                f"rerun with the same settings to continue it, or choose another --out")
        return workdir
    if (out / "meta" / "info.json").is_file():
        raise CollectError(f"{out} already holds a finished dataset; choose another --out "
                           "(several datasets merge with lerobot-edit-dataset --operation.type merge)")
    if out.exists() and any(out.iterdir()):
        raise CollectError(f"{out} exists and is not empty: choose a new directory for --out")
    workdir.mkdir(parents=True)
    (workdir / "config.json").write_text(json.dumps(_settings(cfg), indent=2))
    return workdir


def collect(cfg: CollectConfig, progress: bool = True) -> dict:
    """Run (or continue) a collection; returns its summary. Raises CollectError on failure and
    KeyboardInterrupt when interrupted (what is on disk stays, for the next run)."""
    if cfg.out is None:
        raise CollectError("--out is required: the directory of the new crash dataset")
    worlds = resolve_worlds(cfg.worlds)
    units = plan_units(cfg, worlds)
    workdir = _prepare(cfg)
    labeling = cfg.labeling.info(cfg.fps, [world_name(w) for w in worlds])
    states = {u.name: UnitState(workdir / u.name) for u in units}
    total = sum(u.quota for u in units)
    done = sum(min(states[u.name].kept, u.quota) for u in units)
    started = time.monotonic()
    todo = [u for u in units if states[u.name].kept < u.quota or states[u.name].staged]
    flight_s = 0.0
    if todo:
        from tqdm import tqdm

        bar = tqdm(total=total, initial=done, unit="crash", desc=f"collect {Path(cfg.out).name}",
                   disable=not progress, smoothing=0.05, dynamic_ncols=True)
        tally = _Progress(bar, sum(s.dropped for s in states.values()))
        try:
            (_run_here if cfg.workers == 1 else _run_workers)(cfg, todo, workdir, labeling, tally)
        finally:
            bar.close()
        flight_s = tally.flight_s
    return _merge(cfg, units, workdir, labeling,
                  {"wall_s": time.monotonic() - started, "flight_s_this_run": flight_s})


class _Progress:
    """The bar (crashes/s and time left) and the run's tallies, fed by the units' reports."""

    def __init__(self, bar, dropped: int):
        self.bar, self.dropped, self.flight_s = bar, dropped, 0.0

    def report(self, what: str) -> None:
        if what == "crash":
            self.bar.update(1)
        elif what == "dropped":
            self.dropped += 1
            self.bar.set_postfix(too_short=self.dropped, refresh=False)
        elif what.startswith("flight "):
            self.flight_s += float(what.split()[1])


def _run_here(cfg, todo, workdir, labeling, progress: _Progress) -> None:
    """One worker: the units one after the other, in this process."""
    quiet_video_logs()
    for unit in todo:
        collect_unit(cfg, unit, workdir, labeling, progress.report)


def _run_workers(cfg, todo, workdir, labeling, progress: _Progress) -> None:
    """``cfg.workers`` processes taking units from a queue; their reports come back on another."""
    # Workers fork from a fresh server process that has imported this module once (MuJoCo's GL
    # context and torch's threads must not be inherited from a process that used them).
    ctx = mp.get_context("forkserver")
    ctx.set_forkserver_preload([__name__])
    tasks, events = ctx.Queue(), ctx.Queue()
    for unit in todo:
        tasks.put(unit)
    workers = [ctx.Process(target=_worker, args=(cfg, workdir, labeling, tasks, events), daemon=True)
               for _ in range(min(cfg.workers, len(todo)))]
    try:
        for w in workers:
            w.start()
        finished = 0
        while finished < len(todo):
            try:
                name, what = events.get(timeout=1.0)
            except queue.Empty:
                dead = [w for w in workers if not w.is_alive() and w.exitcode not in (0, None)]
                if dead:
                    raise CollectError(
                        f"a worker stopped (exit code {dead[0].exitcode}); the crashes collected so far "
                        f"are kept in {cfg.out}: run the same command again to continue") from None
                if not any(w.is_alive() for w in workers) and events.empty():
                    raise CollectError("the workers stopped before the collection was complete; "
                                       "run the same command again to continue") from None
                continue
            if what == "done":
                finished += 1
            elif what.startswith("error "):
                raise CollectError(f"collecting in {name} failed; what is on disk is kept, run the same "
                                   f"command again to continue once the cause is fixed:\n{what[6:]}")
            else:
                progress.report(what)
    finally:
        for w in workers:
            if w.is_alive():
                w.terminate()
        for w in workers:
            w.join()


def _merge(cfg: CollectConfig, units: list[Unit], workdir: Path, labeling: dict, run: dict) -> dict:
    """Aggregate every segment into OUT with LeRobot's aggregate_datasets, then add the card."""
    from lerobot.datasets.aggregate import aggregate_datasets

    from lerobot_crash.datasets.card import summarize, write_card

    segments = [seg for u in units for seg in UnitState(workdir / u.name).segments]
    if not segments:
        raise CollectError("no trajectory long enough to keep was collected; see --labeling.positive_s / negative_s")
    merged = workdir / "merged"
    if merged.exists():
        shutil.rmtree(merged)
    quiet_video_logs()
    aggregate_datasets([cfg.repo_id] * len(segments), cfg.repo_id, roots=segments, aggr_root=merged)
    dropped = sum(UnitState(workdir / u.name).dropped for u in units)
    provenance = {"made_by": "lerobot-crash collect", "settings": _settings(cfg),
                  "too_short_dropped": dropped, **run}
    (merged / "meta" / "collect.json").write_text(json.dumps(provenance, indent=2))
    write_card(merged, cfg.repo_id)
    out = Path(cfg.out)
    for entry in merged.iterdir():
        target = out / entry.name
        if target.is_dir():
            shutil.rmtree(target)
        elif target.exists():
            target.unlink()
        os.replace(entry, target)
    shutil.rmtree(workdir)
    summary = summarize(out)
    summary["too_short_dropped"] = dropped
    summary.update(run)
    return summary


def main(argv: list[str] | None = None) -> int:
    try:
        cfg = draccus.parse(CollectConfig, args=sys.argv[1:] if argv is None else argv)
    except ValueError as exc:
        print(f"lerobot-crash collect: {exc}", file=sys.stderr)
        return 2
    try:
        summary = collect(cfg)
    except CollectError as exc:
        print(f"lerobot-crash collect: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"\nlerobot-crash collect: interrupted; what was collected is kept in {cfg.out}: "
              "run the same command again to continue", file=sys.stderr)
        return 130
    wall = summary["wall_s"]
    print(f"{cfg.out}: {summary['crashes']} crashes, {summary['frames']} frames "
          f"({summary['positive']} positive, {summary['negative']} negative, {summary['unlabeled']} unlabeled), "
          f"{summary['too_short_dropped']} too short to split dropped; "
          f"{summary['flight_h']:.2f} h of simulated flight in {wall:.0f} s")
    return 0

