"""What ``robot-nav bench`` does: many episodes in worker processes, one row each.

Whatever applies to every episode (scenarios, rule files) is checked before the pool starts;
whatever fails inside an episode comes back as a failed row, so nothing but plain data crosses
the pool.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import fcntl
import hashlib
import json
import math
import multiprocessing
import os
import signal
import statistics
import sys
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .commands import CommandError, UsageError, configurations, options, reachable
from .core.scenario import Scenario, load_scenario
from .episodes import Configured, run_named
from .planners import config_rulebases, rulebases_used
from .progress import Progress
from .results import ResultsFile, episode_key, read_rows
from .rulebases import rulebase_path
from .sim.generate import generate_scenarios
from .sim.runner import METRICS, EpisodeOptions, EpisodeResult

__all__ = ["bench", "results_table", "run_jobs", "summarize", "worker_count"]


@dataclass(frozen=True)
class _Job:
    scenario: Scenario
    planner: str
    options: EpisodeOptions
    out: Path
    plots: str
    timeout: float | None
    configured: Configured = field(default_factory=Configured)  # its preset and knobs, if any

    def identity(self) -> str:
        """What defines this episode, hashed: its content, not how its files were named (a
        scenario's or configuration's path), so the same episode has one key from any folder.
        (Code is not part of it: after a change of planner code, run without --resume.)"""
        options = {k: v for k, v in dataclasses.asdict(self.options).items()
                   if k not in ("rulebases", "keep_stages", "gui")}
        scenario = {k: v for k, v in dataclasses.asdict(self.scenario).items() if k != "source"}
        configured = {k: v for k, v in self.configured.metrics().items()
                      if k != "planner_config_file"}
        return episode_key({"scenario": scenario, "planner": self.planner,
                            "configured": configured, "rule_files": _rule_file_hashes(self),
                            "options": options})


def _rule_file_hashes(job: _Job) -> dict[str, str]:
    """The contents, hashed, of every rule file the job's planner reads: an edited file is
    another episode, though its path is the same."""
    config = job.configured.config
    files: dict[str, Any] = dict(config_rulebases(config)) if config else {}
    files.update(job.options.rulebases)
    return {name: hashlib.sha256(rulebase_path(name, files).read_bytes()).hexdigest()
            for name in rulebases_used(job.planner, config)}


class _Expired(BaseException):
    """An episode's time is up. Not an Exception (TimeoutError is an OSError), so that no
    handler on the way, such as one around reading a file, takes it for an error of its own."""


def _work(job: _Job) -> dict[str, Any]:
    """One episode's metrics, or a failed row with the error: no exception crosses the pool
    (one that does not unpickle would hang it), and one broken episode spares the others."""
    try:
        with _time_limit(job.timeout):
            return _episode(job)
    except _Expired as exc:
        return _failed(job, f"TimeoutError: {exc}")
    except Exception as exc:  # every failure, whatever it is, is reported in its row
        message = (str(exc).strip().splitlines() or [""])[0]
        return _failed(job, f"{type(exc).__name__}: {message}".rstrip(": "))


def _failed(job: _Job, error: str) -> dict[str, Any]:
    return {**dict.fromkeys(METRICS, ""), "scenario": job.scenario.name, "planner": job.planner,
            "reached": False, "stop_reason": "error", "spl": 0.0, "error": error}


@contextlib.contextmanager
def _time_limit(seconds: float | None) -> Iterator[None]:
    """Raise `_Expired` in this (the worker's main) thread after ``seconds``."""
    if seconds is None:
        yield
        return

    def expire(signum: int, frame: object) -> None:
        raise _Expired(f"the episode took more than {seconds:g} s (--episode-timeout)")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _episode(job: _Job) -> dict[str, Any]:
    result = run_named(job.scenario, job.planner, job.options, configured=job.configured)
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
        found.extend(reachable(load_scenario(f)) for f in files)
    if args.generate:
        found.extend(generate_scenarios(*args.generate))
    if not found:
        raise UsageError("no scenarios: give files or folders, or --generate SEED:COUNT")
    return found


def bench(args: argparse.Namespace) -> int:
    configured = configurations(args, args.planner)
    episode = options(args, configured)
    scenarios = _scenarios(args)
    out = Path(args.out)
    with _locked(out):
        return _bench(args, [_Job(s, p, episode, out, args.plots, args.episode_timeout,
                                  configured[p])
                             for s in scenarios for p in args.planner])


def worker_count(requested: int | None, episodes: int) -> int:
    """Never more processes than episodes; unless asked for more, no more than the CPUs."""
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return max(1, min(requested or cpus or 1, episodes))


@contextlib.contextmanager
def _locked(out: Path) -> Iterator[None]:
    """Hold ``out/.lock`` for the whole bench: two benches into one folder would both report
    success while the second overwrote the first's rows."""
    out.mkdir(parents=True, exist_ok=True)
    with (out / ".lock").open("a") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise CommandError(f"{out} is in use by another robot-nav bench (it holds "
                               f"{out / '.lock'}); wait for it or choose another --out") from None
        yield


def _bench(args: argparse.Namespace, jobs: list[_Job]) -> int:
    out = jobs[0].out
    keys = {id(j): j.identity() for j in jobs}  # once: a file edited meanwhile changes no key
    results = ResultsFile(out / "results.csv", keys.values(), resume=args.resume)
    try:
        todo = [j for j in jobs if keys[id(j)] not in results.done]
        if args.resume:
            print(f"resuming: {len(jobs) - len(todo)} of {len(jobs)} episodes are in "
                  f"{results.path}", file=sys.stderr)
        if todo:
            _run(args, todo, results, keys)
    except KeyboardInterrupt:
        results.close()
        print(f"robot-nav bench: interrupted; {len(results.rows)} of {len(jobs)} episodes are "
              f"in {results.path}; run the same command with --resume to finish them",
              file=sys.stderr)
        return 130
    rows = results.finish()
    return _summarize(rows, out, args.planner)


def _run(args: argparse.Namespace, jobs: list[_Job], results: ResultsFile,
         keys: dict[int, str]) -> None:
    workers = worker_count(args.workers, len(jobs))
    print(f"{len(jobs)} episode{'s' if len(jobs) > 1 else ''} in {workers} worker "
          f"process{'es' if workers > 1 else ''}", file=sys.stderr)
    with Progress(len(jobs)) as progress:
        for job, row in run_jobs(jobs, workers):
            results.append({**job.configured.metrics(), **row, "key": keys[id(job)]})
            progress.update(row["scenario"], row["planner"], row["error"])


def _summarize(rows: list[dict[str, Any]], out: Path, planners: list[str]) -> int:
    """results.md from the rows, the table printed, and the count of failed rows: exit 1
    when any failed."""
    table = results_table(rows, planners)
    (out / "results.md").write_text(table)
    print(table, end="")
    print(f"wrote {out / 'results.csv'} and {out / 'results.md'}")
    failed = sum(1 for m in rows if m["error"])
    if failed:
        print(f"robot-nav bench: {failed} of {len(rows)} episodes failed with an error (the "
              f"error column of {out / 'results.csv'})", file=sys.stderr)
    return 1 if failed else 0


def summarize(args: argparse.Namespace) -> int:
    """``robot-nav summarize DIR``: results.md again from DIR/results.csv (after --resume, an
    interrupted bench, or an edit of the rows)."""
    path = Path(args.folder) / "results.csv"
    if not path.is_file():
        raise CommandError(f"{path}: no such file (robot-nav bench writes it)")
    rows = read_rows(path)
    if not rows:
        raise CommandError(f"{path}: no episodes in it")
    return _summarize(rows, Path(args.folder), list(dict.fromkeys(r["planner"] for r in rows)))


def run_jobs(jobs: list[_Job], workers: int,
             work: Callable[[_Job], dict[str, Any]] = _work
             ) -> Iterator[tuple[_Job, dict[str, Any]]]:
    """Each job with its row, as it finishes. A worker that dies outright (killed, out of memory, a
    crash in native code) breaks the pool: the episodes it takes with it become failed rows,
    where multiprocessing.Pool would wait for them for ever."""
    pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"))
    try:
        futures = {pool.submit(work, job): job for job in jobs}
        for future in as_completed(futures):
            job = futures[future]
            try:
                yield job, future.result()
            except BrokenProcessPool:
                yield job, _failed(job, "WorkerDied: a worker process died (killed or "
                                   "crashed) before this episode finished")
    except BaseException:  # Ctrl-C, or the reader stopped: no episode may run on unseen
        _stop(pool)
        raise
    pool.shutdown()


def _stop(pool: ProcessPoolExecutor) -> None:
    """Cancel what has not started and end the workers now: shutdown() alone would wait for
    every queued episode. (Python 3.14 has pool.terminate_workers(); 3.11 has no public way.)"""
    processes = list(getattr(pool, "_processes", {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()
    for process in processes:
        process.join(5)


def results_table(rows: list[dict[str, Any]], planners: list[str]) -> str:
    """A markdown table, one row per planner; failed rows (an ``error``) count as failures
    and are left out of the measurements."""
    lines = ["| planner | episodes | success | reached | collisions | SPL | path / oracle | "
             "danger m | needless danger m | decision ms | errors |", "|---|" + "---:|" * 10]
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
            f"{_mean([m['needless_danger_m'] for m in ran]):.2f} | "
            f"{statistics.median(m['decision_ms_median'] for m in ran) if ran else math.nan:.2f}"
            f" | {len(mine) - len(ran)} |")
    return "\n".join(lines) + "\n"


def _mean(values: list[float]) -> float:
    return statistics.mean(values) if values else math.nan
