"""Episodes by name, for the command line, the bench scripts and the tests: the planner built
from its name and the options' rule files, the packaged vision, then `run_episode`.

`robot.sim.runner.run_episode` takes built parts; this is the one place that builds them from
names, so a configured planner or another vision needs no edit here, just another caller.
"""

from __future__ import annotations

from collections.abc import Callable

from .core.scenario import Scenario
from .planners import make_planner
from .sim.runner import EpisodeOptions, EpisodeResult, run_episode
from .vision import VisionPipeline, load_vision_config

__all__ = ["run_named"]


def run_named(scenario: Scenario, planner: str, options: EpisodeOptions | None = None,
              progress: Callable[[int, int, float], None] | None = None) -> EpisodeResult:
    """Walk ``scenario`` with the named planner (`robot.planners.PLANNERS`)."""
    options = options or EpisodeOptions()
    built = make_planner(planner, rulebases=options.rulebases, scenario=scenario)
    return run_episode(scenario, built, vision=VisionPipeline(load_vision_config()),
                       options=options, progress=progress)
