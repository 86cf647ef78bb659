"""What ``robot-nav run``, ``bench`` and ``generate`` do; `robot.cli` parses and reports."""

from __future__ import annotations

import argparse
import contextlib
import csv
import json
import math
import multiprocessing
import signal
import statistics
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .maps import oracle_path
from .planners import RULEBASES, load_rulebases
from .sim.generate import generate_scenarios, write_scenarios
from .sim.runner import METRICS, EpisodeOptions, EpisodeResult, run_episode
from .sim.scenario import Scenario, load_scenario

__all__ = ["UsageError", "bench", "generate", "run"]


class UsageError(Exception):
    """A command line that cannot be acted on (exit 2)."""


def _options(args: argparse.Namespace, planners: list[str], *,
             keep_stages: bool = False) -> EpisodeOptions:
    """The episode options; every rule file the planners read is loaded and checked against
    the planner's interface here, so a bad one stops the command before any episode."""
    rulebases = dict(args.rulebase)
    used = [name for p in planners for name in RULEBASES.get(p, {})]
    for name, path in rulebases.items():
        if name not in used:
            who = f"planner {planners[0]} uses" if len(planners) == 1 else \
                f"planners {', '.join(planners)} use"
            what = f"only {', '.join(dict.fromkeys(used))}" if used else "no rule file"
            raise UsageError(f"--rulebase {name}={path}: the {who} {what}")
    for planner in planners:
        load_rulebases(planner, rulebases)
    return EpisodeOptions(resolution=args.resolution, seed=args.seed, max_steps=args.max_steps,
                          image_sigma=args.image_sigma, salt_pepper=args.salt_pepper,
                          brightness=args.brightness, slip=args.slip,
                          odometry_drift=args.odometry_drift,
                          rulebases=rulebases, keep_stages=keep_stages,
                          gui=getattr(args, "gui", False))


def summary(m: dict[str, Any]) -> str:
    """One line for people: what happened in an episode."""
    outcome = f"reached the goal in {m['steps']} steps" if m["reached"] else \
        f"stopped ({m['stop_reason']}) after {m['steps']} steps, {m['final_distance_m']:.2f} m " \
        "short of the goal"
    return (f"{m['scenario']} / {m['planner']}: {outcome}; walked {m['path_length_m']:.2f} m "
            f"(oracle {m['oracle_length_m']:.2f} m, SPL {m['spl']:.2f}), {m['collisions']} "
            f"collisions, {m['danger_length_m']:.2f} m on danger, decisions "
            f"{m['decision_ms_median']:.2f} ms median")


def _reachable(scenario: Scenario) -> Scenario:
    """The scenario, once the full-map oracle has found a path (else UnreachableError)."""
    oracle_path(scenario)
    return scenario


def run(args: argparse.Namespace) -> int:
    from .sim.report import write_metrics, write_path_png, write_video

    scenario = _reachable(load_scenario(args.scenario))
    options = _options(args, [args.planner], keep_stages=args.video)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    tty = sys.stderr.isatty()

    def progress(step: int, total: int, distance: float) -> None:
        if tty or step % 50 == 0:
            print(f"{chr(13) if tty else ''}{scenario.name} / {args.planner}: step {step}/"
                  f"{total}, {distance:.2f} m to the goal", end="" if tty else "\n",
                  file=sys.stderr, flush=True)

    result = run_episode(scenario, args.planner, options, progress)
    if tty:
        print(file=sys.stderr)
    written = [write_metrics(result, out), write_path_png(result, out)]
    if args.video:
        video = write_video(result, out)
        if video is not None:
            written.append(video)
    print(summary(result.metrics))
    for path in written:
        print(f"  wrote {path}")
    return 0


def generate(args: argparse.Namespace) -> int:
    paths = write_scenarios(generate_scenarios(args.seed, args.count), Path(args.out))
    print(f"wrote {len(paths)} scenarios to {args.out}")
    return 0


# --- bench ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class _Job:
    scenario: Scenario
    planner: str
    options: EpisodeOptions
    out: Path
    plots: str
    timeout: float | None


def _work(job: _Job) -> dict[str, Any]:
    """One episode's metrics, or a failed row with the error: no exception crosses the pool
    (one that does not unpickle would hang it), and one broken episode spares the others."""
    try:
        with _time_limit(job.timeout):
            return _episode(job)
    except Exception as exc:  # every failure, whatever it is, is reported in its row
        message = (str(exc).strip().splitlines() or [""])[0]
        return {**dict.fromkeys(METRICS, ""), "scenario": job.scenario.name,
                "planner": job.planner, "reached": False, "stop_reason": "error", "spl": 0.0,
                "error": f"{type(exc).__name__}: {message}".rstrip(": ")}


@contextlib.contextmanager
def _time_limit(seconds: float | None) -> Iterator[None]:
    """Raise TimeoutError in this (the worker's main) thread after ``seconds``."""
    if seconds is None:
        yield
        return

    def expire(signum: int, frame: object) -> None:
        raise TimeoutError(f"the episode took more than {seconds:g} s (--episode-timeout)")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _episode(job: _Job) -> dict[str, Any]:
    result = run_episode(job.scenario, job.planner, job.options)
    if job.plots == "all" or (job.plots == "failures" and not _success(result)):
        from .sim.report import write_path_png

        folder = job.out / "episodes" / f"{job.scenario.name}--{job.planner}"
        folder.mkdir(parents=True, exist_ok=True)
        write_path_png(result, folder)
        (folder / "metrics.json").write_text(json.dumps(result.metrics, indent=2) + "\n")
    return {**result.metrics, "error": ""}


def _success(result: EpisodeResult) -> bool:
    return result.reached and result.metrics["collisions"] == 0


def _scenarios(args: argparse.Namespace) -> list[Scenario]:
    found: list[Scenario] = []
    for item in args.scenarios:
        path = Path(item)
        files = sorted(path.glob("*.yaml")) if path.is_dir() else [path]
        if path.is_dir() and not files:
            raise UsageError(f"{path}: no *.yaml scenarios in this folder")
        found.extend(_reachable(load_scenario(f)) for f in files)
    if args.generate:
        found.extend(generate_scenarios(*args.generate))
    if not found:
        raise UsageError("no scenarios: give files or folders, or --generate SEED:COUNT")
    return found


def bench(args: argparse.Namespace) -> int:
    options = _options(args, args.planner)
    scenarios = _scenarios(args)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    jobs = [_Job(s, p, options, out, args.plots, args.episode_timeout)
            for s in scenarios for p in args.planner]
    rows = []
    context = multiprocessing.get_context("spawn")
    with context.Pool(max(1, args.workers)) as pool:
        for k, metrics in enumerate(pool.imap_unordered(_work, jobs), start=1):
            rows.append(metrics)
            done = int(30 * k / len(jobs))
            print(f"\r[{'#' * done}{'.' * (30 - done)}] {k}/{len(jobs)} episodes",
                  end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    rows.sort(key=lambda m: (m["planner"], m["scenario"]))
    _write_csv(rows, out / "results.csv")
    table = results_table(rows, args.planner)
    (out / "results.md").write_text(table)
    print(table, end="")
    print(f"wrote {out / 'results.csv'} and {out / 'results.md'}")
    failed = sum(1 for m in rows if m["error"])
    if failed:
        print(f"robot-nav bench: {failed} of {len(rows)} episodes failed with an error (the "
              f"error column of {out / 'results.csv'})", file=sys.stderr)
    return 1 if failed else 0


def _write_csv(rows: list[dict[str, Any]], path: Path) -> None:
    fields = [k for k in METRICS if k != "rulebases"]
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, [*fields, "error"], extrasaction="ignore",
                                lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)


def results_table(rows: list[dict[str, Any]], planners: list[str]) -> str:
    """A markdown table, one row per planner; failed rows (an ``error``) count as failures
    and are left out of the measurements."""
    lines = ["| planner | episodes | success | reached | collisions | SPL | path / oracle | "
             "danger m | decision ms | errors |", "|---|" + "---:|" * 9]
    for planner in planners:
        mine = [m for m in rows if m["planner"] == planner]
        if not mine:
            continue
        ran = [m for m in mine if not m.get("error")]  # a failed row has no measurements
        reached = [m for m in ran if m["reached"]]
        success = [m for m in reached if m["collisions"] == 0]
        ratio = [m["path_length_m"] / m["oracle_length_m"] for m in reached
                 if m["oracle_length_m"] > 0]
        lines.append(
            f"| {planner} | {len(mine)} | {len(success) / len(mine):.0%} | "
            f"{len(reached) / len(mine):.0%} | {sum(m['collisions'] for m in ran)} | "
            f"{statistics.mean(m['spl'] for m in mine):.2f} | "
            f"{_mean(ratio):.2f} | {_mean([m['danger_length_m'] for m in ran]):.2f} | "
            f"{statistics.median(m['decision_ms_median'] for m in ran) if ran else math.nan:.2f}"
            f" | {len(mine) - len(ran)} |")
    return "\n".join(lines) + "\n"


def _mean(values: list[float]) -> float:
    return statistics.mean(values) if values else math.nan
