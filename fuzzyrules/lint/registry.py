"""Every lint check, listed once and explicitly (as yamllint lists its rules): adding a check
means writing it in the module of its family and naming it here, nothing else."""

from __future__ import annotations

from collections.abc import Iterable

from . import coverage, redundancy, usage
from .check import Check

__all__ = ["ALL", "CHECKS"]

ALL: tuple[Check, ...] = (
    usage.unused_input,
    usage.unused_term,
    usage.unused_constant,
    usage.unused_term_set,
    usage.output_never_assigned,
    usage.empty_rule_base,
    usage.duplicate_rule_id,
    usage.unknown_noqa_code,
    redundancy.duplicate_rule,
    redundancy.conflicting_rules,
    redundancy.subsumed_rule,
    redundancy.dead_rule,
    redundancy.read_before_concluded,
    coverage.coverage_gap,
    coverage.not_epsilon_complete,
    coverage.indistinguishable_terms,
    coverage.formula_can_fail,
)


def _by_code(checks: Iterable[Check]) -> dict[str, Check]:
    found: dict[str, Check] = {}
    for c in checks:
        if c.code in found:
            raise ValueError(f"two checks for {c.code}")
        found[c.code] = c
    return found


CHECKS: dict[str, Check] = _by_code(ALL)  # by code, in the order of ALL
