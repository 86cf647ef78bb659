"""The planners, by name. Each takes the view grid and odometry and returns a move.

    planner = make_planner("fuzzy-mdp")                      # the `default` preset
    planner = make_planner("fuzzy-mdp", config=preset("paper"))        # the paper's method
    planner = make_planner("fuzzy-mdp", rulebases={"reward": "my_reward.rules"})
    planner = make_planner("astar-oracle", scenario=scenario)  # the oracle needs the map

`mdp`, `mdp-linear` and `fuzzy-mdp` name configurations (`FAMILY`) of one planner,
`MDPPlanner`; the others are planners of their own.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import fuzzyrules

from ..core.motion import Move
from ..core.scenario import Scenario
from ..rulebases import RULEBASE_DIR, Interface, Overrides, load_engine
from .base import Observation, Planner
from .baselines import AStarOracle, Bug2
from .config import MDPConfig, preset
from .linguistic import Linguistic
from .mdp import MDPPlanner
from .potential_field import PotentialField

__all__ = ["FAMILY", "PLANNERS", "Move", "Observation", "Planner", "config_rulebases",
           "load_rulebases", "make_planner", "rulebases_used"]

FAMILY = {"mdp": "mdp", "mdp-linear": "mdp-linear", "fuzzy-mdp": "default"}
"""The MDP family's planner names and the preset each runs unless told otherwise."""


def rulebases_used(planner: str, config: MDPConfig | None = None) -> dict[str, Interface]:
    """The rule files the planner reads, by name, with what it gives them and reads back."""
    if planner == "linguistic":
        return dict(Linguistic.RULEBASES)
    if planner not in FAMILY:
        return {}
    config = config or preset(FAMILY[planner])
    names = ("reward", "heading") if config.action == "heading" else ("reward",)
    return {n: MDPPlanner.RULEBASES[n] for n in names}


def config_rulebases(config: MDPConfig) -> dict[str, Path]:
    """The configuration's rule files: a name shipped in robot/rulebases, else a path."""
    def where(value: str) -> Path:
        shipped = RULEBASE_DIR / value
        return shipped if "/" not in value and shipped.is_file() else Path(value)
    return {"reward": where(config.reward), "heading": where(config.heading)}


def load_rulebases(planner: str, overrides: Overrides | None = None,
                   config: MDPConfig | None = None) -> list[fuzzyrules.Engine]:
    """The engines of the planner's rule files, each checked against its interface: a
    mismatch is a `fuzzyrules.RuleBaseError` before any episode starts. ``overrides`` (the
    command line's --rulebase) win over the configuration's files."""
    files: dict[str, Any] = {}
    if planner in FAMILY:
        files.update(config_rulebases(config or preset(FAMILY[planner])))
    files.update(overrides or {})
    return [load_engine(name, files, needs)
            for name, needs in rulebases_used(planner, config).items()]


def _family(name: str, o: Mapping[str, Any]) -> Planner:
    config = o["config"] or preset(FAMILY[name])
    engines = dict(zip(rulebases_used(name, config),
                       load_rulebases(name, o["rulebases"], config), strict=True))
    return MDPPlanner(config, reward=engines["reward"], heading=engines.get("heading"),
                      name=name)


def _linguistic(o: Mapping[str, Any]) -> Planner:
    (rules,) = load_rulebases("linguistic", o["rulebases"])
    return Linguistic(rules=rules)


def _oracle(o: Mapping[str, Any]) -> Planner:
    if o["scenario"] is None:
        raise ValueError("astar-oracle needs the scenario: it plans on the full map")
    return AStarOracle(o["scenario"])


Factory = Callable[[Mapping[str, Any]], Planner]

PLANNERS: dict[str, Factory] = {
    "potential-field": lambda o: PotentialField(),
    "linguistic": _linguistic,
    "mdp": lambda o: _family("mdp", o),
    "mdp-linear": lambda o: _family("mdp-linear", o),
    "fuzzy-mdp": lambda o: _family("fuzzy-mdp", o),
    "astar-oracle": _oracle,
    "bug2": lambda o: Bug2(),
}


def make_planner(name: str, *, rulebases: Overrides | None = None,
                 scenario: Scenario | None = None, config: MDPConfig | None = None) -> Planner:
    """A fresh planner; ``rulebases`` maps rule-base names to edited files, ``config`` sets
    an MDP-family planner's knobs (its preset by default, `FAMILY`)."""
    if name not in PLANNERS:
        raise KeyError(f"unknown planner {name!r}; the planners are {', '.join(PLANNERS)}")
    if config is not None and name not in FAMILY:
        raise ValueError(f"planner {name} has no configuration; the configurable planners "
                         f"are {', '.join(FAMILY)}")
    return PLANNERS[name]({"rulebases": rulebases or {}, "scenario": scenario,
                           "config": config})
