"""fuzzyrules: a fast Takagi-Sugeno fuzzy inference engine with declarative rule files.

    import fuzzyrules
    engine = fuzzyrules.load("robot/rulebases/reward.rules").compile()
    engine.evaluate(obstacle=0.1, danger=0.0, free=0.9, target=0.0)["reward"]
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .engine.engine import Engine, Explanation
from .errors import (
    Diagnostic,
    ExportError,
    FuzzyRulesError,
    InputError,
    RuleBaseError,
    RuleFileNotFoundError,
)
from .loading import dump, load, loads
from .rule_base import RuleBase, Variables

if TYPE_CHECKING:
    from .fitting import fit, genfis

__version__ = "0.1.0"

__all__ = [
    "Diagnostic",
    "Engine",
    "Explanation",
    "ExportError",
    "FuzzyRulesError",
    "InputError",
    "RuleBase",
    "RuleBaseError",
    "RuleFileNotFoundError",
    "Variables",
    "__version__",
    "dump",
    "fit",
    "genfis",
    "load",
    "loads",
]


def __getattr__(name: str) -> Any:
    """`fit` and `genfis` on first use: fitting is not needed to load and evaluate, and
    importing it cost a sixth of ``import fuzzyrules``."""
    if name in ("fit", "genfis"):
        from . import fitting

        return getattr(fitting, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
