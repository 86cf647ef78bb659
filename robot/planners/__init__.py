"""The planners, by name. Each takes the view grid and odometry and returns a move.

    planner = make_planner("fuzzy-mdp")                      # the shipped rule files
    planner = make_planner("fuzzy-mdp", rulebases={"reward": "my_reward.rules"})
    planner = make_planner("astar-oracle", scenario=scenario)  # the oracle needs the map
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import fuzzyrules

from ..core.motion import Move
from ..core.scenario import Scenario
from ..rulebases import Interface, Overrides, load_engine
from .base import Observation, Planner
from .baselines import AStarOracle, Bug2
from .fuzzy_mdp import FuzzyMDP
from .linguistic import Linguistic
from .mdp import LinearReward, MDPPlanner
from .potential_field import PotentialField

__all__ = ["PLANNERS", "RULEBASES", "Move", "Observation", "Planner", "load_rulebases",
           "make_planner"]

Factory = Callable[[Mapping[str, Any]], Planner]

RULEBASES: dict[str, Mapping[str, Interface]] = {
    "fuzzy-mdp": FuzzyMDP.RULEBASES,
    "linguistic": Linguistic.RULEBASES,
}
"""The rule files each planner reads, by name, with what it gives them and reads back."""


def load_rulebases(planner: str, overrides: Overrides | None = None) -> list[fuzzyrules.Engine]:
    """The engines of the planner's rule files in `RULEBASES` order, each checked against its
    interface: a mismatch is a `fuzzyrules.RuleBaseError` before any episode starts."""
    return [load_engine(name, overrides, needs)
            for name, needs in RULEBASES.get(planner, {}).items()]


def _fuzzy_mdp(o: Mapping[str, Any]) -> Planner:
    reward, heading = load_rulebases("fuzzy-mdp", o["rulebases"])  # FuzzyMDP.RULEBASES order
    return FuzzyMDP(reward=reward, heading=heading)


def _linguistic(o: Mapping[str, Any]) -> Planner:
    (rules,) = load_rulebases("linguistic", o["rulebases"])
    return Linguistic(rules=rules)


def _mdp_linear(o: Mapping[str, Any]) -> Planner:
    # eq. 40 as sec. 4.1 criticises it: danger costs little more than free ground (-0.2 against
    # -0.1) on the MDP's scale, where an obstacle costs -5
    return MDPPlanner(LinearReward(danger=-0.2), name="mdp-linear")


def _oracle(o: Mapping[str, Any]) -> Planner:
    if o["scenario"] is None:
        raise ValueError("astar-oracle needs the scenario: it plans on the full map")
    return AStarOracle(o["scenario"])


PLANNERS: dict[str, Factory] = {
    "potential-field": lambda o: PotentialField(),
    "linguistic": _linguistic,
    "mdp": lambda o: MDPPlanner(),
    "mdp-linear": _mdp_linear,
    "fuzzy-mdp": _fuzzy_mdp,
    "astar-oracle": _oracle,
    "bug2": lambda o: Bug2(),
}


def make_planner(name: str, *, rulebases: Overrides | None = None,
                 scenario: Scenario | None = None) -> Planner:
    """A fresh planner; ``rulebases`` maps rule-base names to edited files."""
    if name not in PLANNERS:
        raise KeyError(f"unknown planner {name!r}; the planners are {', '.join(PLANNERS)}")
    return PLANNERS[name]({"rulebases": rulebases or {}, "scenario": scenario})
