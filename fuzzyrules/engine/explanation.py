"""What `Engine.explain` returns: every rule's activation, its propositions' membership degrees,
and a text for people (the one ``fuzzyrules eval --explain`` prints)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import model as m
from .membership import FAMILIES, FloatArray
from .operators import apply_hedges

if TYPE_CHECKING:
    from ..rule_base import RuleBase

__all__ = ["Explanation", "RuleActivation", "proposition_degrees"]


@dataclass(frozen=True)
class RuleActivation:
    """One rule's part: its strength (weight x degree), the values its consequents give, and
    each proposition of its antecedent with that proposition's membership degree."""

    rule: m.Rule
    strength: Any
    consequents: dict[str, Any]
    propositions: tuple[tuple[m.Proposition, Any], ...] = ()

    @property
    def span(self) -> Any:
        return self.rule.span


@dataclass(frozen=True)
class Explanation:
    """What `Engine.explain` returns: the (clipped) inputs, the outputs, every rule's part."""

    inputs: dict[str, Any]
    outputs: dict[str, Any]
    rules: tuple[RuleActivation, ...]

    def fired(self, threshold: float = 0.0) -> list[RuleActivation]:
        """Rules whose strength exceeds ``threshold`` (scalar evaluations), strongest first."""
        chosen = [a for a in self.rules if float(np.max(a.strength)) > threshold]
        return sorted(chosen, key=lambda a: -float(np.max(a.strength)))

    def __str__(self) -> str:
        """The outputs, then the rules that fired, strongest first, each with its position,
        strength, consequent values and its propositions' degrees. At one point only: an
        array's explanation is data, not a page of text."""
        if any(np.ndim(v) for v in self.outputs.values()):
            shape = next(np.shape(v) for v in self.outputs.values() if np.ndim(v))
            return f"<Explanation of {len(self.rules)} rules at points of shape {shape}>"
        lines = [f"{name} = {value:.10g}" for name, value in self.outputs.items()]
        lines += ["", "rule activations (strength = weight x degree), strongest first:"]
        fired = self.fired(0.0)
        for activation in fired:
            rule = activation.rule
            values = ", ".join(f"{k} = {v:.6g}" for k, v in activation.consequents.items())
            lines.append(f"  {rule.span}: {rule.label:<10} {activation.strength:10.6g}   "
                         f"{values}")
            lines += [f"      {p.variable} is {' '.join([*p.hedges, p.term])}: {mu:.6g}"
                      for p, mu in activation.propositions]
        silent = len(self.rules) - len(fired)
        if silent:
            lines.append(f"  ({silent} rule{'s' if silent > 1 else ''} did not fire)")
        return "\n".join(lines)


def proposition_degrees(rb: RuleBase, rule: m.Rule, block: FloatArray,
                        shape: Sequence[int],
                        read: Callable[[m.Proposition], FloatArray] | None = None
                        ) -> tuple[tuple[m.Proposition, Any], ...]:
    """Each proposition of ``rule`` with its hedged membership degree at the (clipped) inputs
    ``block`` (inputs, points): what a person checks first when a rule fires unexpectedly.
    ``read`` gives a condition on an output its degree (hedged), from the rules before."""
    index = {v.name: i for i, v in enumerate(rb.inputs)}
    found: list[tuple[m.Proposition, Any]] = []
    for p in m.propositions(rule.antecedent):
        if p.term != m.ANY and rb.is_output(p.variable):
            assert read is not None  # the engine reads conditions on outputs
            mu = read(p)
            found.append((p, float(mu[0]) if not shape else np.reshape(mu, tuple(shape))))
            continue
        if p.term == m.ANY:
            mu = np.ones(block.shape[1])
        else:
            term = rb.input(p.variable).term(p.term)
            assert term is not None  # resolve checked every reference
            mu = FAMILIES[term.family].membership(block[index[p.variable]], term.params)
        mu = apply_hedges(p.hedges, mu)
        found.append((p, float(mu[0]) if not shape else np.reshape(mu, tuple(shape))))
    return tuple(found)
