"""A run on a robot the project does not simulate (a real NAO): only its camera and odometry.

The loop is the simulator's (frame, vision, decision, move), but everything is judged from
the odometry: the goal is given in the start pose's frame, "reached" means the odometry says
so, and no oracle or contact exists. The robot is stopped on every way out of the loop:
the goal, the step limit, no progress, a `RobotStopped` (a fall, a silent camera), Ctrl-C or
any error.
"""

from __future__ import annotations

import contextlib
import itertools
import math
import signal
import statistics
import sys
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .core.motion import Move
from .core.robot import Robot, RobotError, RobotStopped
from .core.scenario import DEFAULT_MAX_STEPS, DEFAULT_STUCK_STEPS, Goal, Pose, StuckWatch
from .planners.base import Observation, Planner
from .vision import VisionPipeline, VisionStages

__all__ = ["LIVE_METRICS", "LiveHook", "LiveLimits", "LiveResult", "LiveStep", "run_live",
           "write_odometry_png"]

LIVE_METRICS = ("scenario", "robot", "planner", "reached", "stop_reason", "message", "steps",
                "path_length_m", "final_distance_m", "decision_ms_median", "wall_s",
                "resolution", "goal", "goal_radius", "rulebases")
"""metrics.json of ``robot-nav live``: `robot.sim.runner.METRICS` without what needs the
true pose or the map (collisions, danger, oracle, SPL), distances from the odometry."""


@dataclass(frozen=True)
class LiveLimits:
    max_steps: int = DEFAULT_MAX_STEPS
    stuck_steps: int = DEFAULT_STUCK_STEPS  # the goal no nearer (by 5 cm) for this many steps


@dataclass(frozen=True)
class LiveStep:
    odometry: Pose  # after the move
    move: Move
    decision_ms: float
    stages: VisionStages | None = None  # kept for a video or report (``keep_stages``)


LiveHook = Callable[[Planner, Observation, Move, LiveStep], None]
"""Called after each decision with the planner (its state as it decided), what it saw, what it
chose and the step: how a live run's report looks inside the planner, as a simulated one's."""


@dataclass
class LiveResult:
    goal: Goal
    steps: list[LiveStep]
    stop_reason: str
    message: str
    metrics: dict[str, Any] = field(default_factory=dict)

    @property
    def reached(self) -> bool:
        return self.stop_reason == "reached"


def run_live(robot: Robot, planner: Planner, vision: VisionPipeline, goal: Goal, *,
             limits: LiveLimits | None = None, name: str = "",
             rulebases: dict[str, str] | None = None,
             progress: Callable[[int, int, float], None] | None = None,
             keep_stages: bool = False, on_step: LiveHook | None = None) -> LiveResult:
    """Walk ``robot`` (called ``name`` in the metrics) to ``goal``, in the start pose's
    frame, with ``planner``, which is reset first; ``keep_stages`` keeps each decision's
    vision stages in its step (for camera.webm), ``on_step`` sees every decision.

    A safety stop (`RobotStopped`), Ctrl-C, SIGTERM or SIGHUP ends the run with that reason
    (``interrupted`` for the signals); any other error propagates, after the robot is stopped.
    """
    limits = limits or LiveLimits()
    planner.reset()
    steps: list[LiveStep] = []
    watch, reason, message = StuckWatch(limits.stuck_steps), "step-limit", ""
    resolution = "?"
    started = time.perf_counter()
    with _signals_as_interrupts():
        try:
            robot.start()
            for step in range(limits.max_steps):
                frame, odometry = robot.frame(), robot.odometry()
                resolution = f"{frame.shape[1]}x{frame.shape[0]}"
                tick = time.perf_counter()
                stages = vision.process_stages(frame)
                observation = Observation(stages.grid, odometry.x, odometry.y, odometry.yaw,
                                          goal.x, goal.y)
                move = planner.decide(observation)
                latency = (time.perf_counter() - tick) * 1e3
                robot.move(move)
                now = robot.odometry()
                steps.append(LiveStep(now, move, latency, stages if keep_stages else None))
                if on_step is not None:
                    on_step(planner, observation, move, steps[-1])
                distance = math.hypot(goal.x - now.x, goal.y - now.y)
                if progress is not None:
                    progress(step + 1, limits.max_steps, distance)
                if goal.reached(now.x, now.y):
                    reason = "reached"
                    break
                if watch.stuck(distance):
                    reason = "stuck"
                    break
        except RobotStopped as exc:
            reason, message = exc.reason, str(exc)
        except KeyboardInterrupt as exc:
            by = exc.args[0] if exc.args else "Ctrl-C"  # or SIGTERM, SIGHUP
            reason, message = "interrupted", f"interrupted ({by})"
        finally:
            with _signals_ignored():
                _stop(robot, sys.exc_info()[1], message)
    wall = time.perf_counter() - started
    result = LiveResult(goal, steps, reason, message)
    result.metrics = _metrics(result, name, planner.name, wall, resolution, rulebases or {})
    return result


def _stop(robot: Robot, error: BaseException | None, stopped_because: str) -> None:
    """Stop ``robot``; if that fails after the run already ended badly (``error`` on its
    way out, or a safety stop or interrupt said in ``stopped_because``), the one message
    says both, since the first is why the run ended and the second that the robot may still
    be walking."""
    try:
        robot.stop()
    except RobotError as failed:
        first = str(error) if error is not None else stopped_because
        if not first:
            raise
        raise RobotError(f"{first}; then {failed}") from error


_STOPPING_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


@contextlib.contextmanager
def _signals_as_interrupts() -> Iterator[None]:
    """SIGTERM and SIGHUP (a ``kill``, a closed terminal or ssh session) end a live run as
    Ctrl-C does, so the robot is stopped and rested whichever way the run is ended."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def interrupt(signum: int, frame: object) -> None:
        raise KeyboardInterrupt(signal.Signals(signum).name)

    previous = {s: signal.signal(s, interrupt) for s in _STOPPING_SIGNALS[1:]}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


@contextlib.contextmanager
def _signals_ignored() -> Iterator[None]:
    """A second Ctrl-C (or a SIGTERM) while the robot is being stopped cannot cut the stop
    short."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, signal.SIG_IGN) for s in _STOPPING_SIGNALS}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def _metrics(result: LiveResult, name: str, planner: str, wall: float, resolution: str,
             rulebases: dict[str, str]) -> dict[str, Any]:
    poses = [Pose(0.0, 0.0, 0.0), *(s.odometry for s in result.steps)]
    path = sum(math.hypot(b.x - a.x, b.y - a.y) for a, b in itertools.pairwise(poses))
    final, goal = poses[-1], result.goal
    return {
        "scenario": "live",
        "robot": name,
        "planner": planner,
        "reached": result.reached,
        "stop_reason": result.stop_reason,
        "message": result.message,
        "steps": len(result.steps),
        "path_length_m": round(path, 4),
        "final_distance_m": round(math.hypot(goal.x - final.x, goal.y - final.y), 4),
        "decision_ms_median": round(statistics.median(s.decision_ms for s in result.steps), 4)
        if result.steps else 0.0,
        "wall_s": round(wall, 3),
        "resolution": resolution,
        "goal": [goal.x, goal.y],
        "goal_radius": goal.radius,
        "rulebases": dict(rulebases),
    }


def write_odometry_png(result: LiveResult, out: Path) -> Path:
    """path.png: the walk as the odometry saw it, in the start pose's frame, and the goal."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    from .sim.report import save_map, walk_span

    goal, m = result.goal, result.metrics
    xs = [0.0, *(s.odometry.x for s in result.steps)]
    ys = [0.0, *(s.odometry.y for s in result.steps)]
    fig, ax = plt.subplots(figsize=(7, 7), dpi=120)
    ax.add_patch(Circle((goal.x, goal.y), goal.radius, facecolor="#1f5fd6", alpha=0.8,
                        label="goal"))
    ax.plot(xs, ys, "-", color="black", linewidth=2,
            label=f"{m['planner']} by odometry ({m['path_length_m']:.2f} m)")
    ax.annotate("", xy=(0.25, 0.0), xytext=(0.0, 0.0), arrowprops={"arrowstyle": "->", "lw": 2})
    ax.plot([0.0], [0.0], "o", color="black", label="start")
    span = walk_span([*zip(xs, ys, strict=True), (goal.x, goal.y)])
    ax.set_xlim(-span, span)
    ax.set_ylim(-span, span)
    ax.grid(True, alpha=0.3)
    return save_map(fig, ax, f"{m['scenario']}: {m['planner']}, {m['stop_reason']} after "
                             f"{m['steps']} steps, {m['final_distance_m']:.2f} m from the goal",
                    out, columns=3)
