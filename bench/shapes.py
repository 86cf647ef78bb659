"""The benchmark's shape matrix: rule bases of the shapes the issue names, and the reward's
hand-written fused numba loop that measures how far the engine is from this machine's limit."""

from __future__ import annotations

import itertools
from collections.abc import Callable
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _terms(family: str, count: int) -> list[str]:
    step = 1.0 / (count - 1)
    made = []
    for k in range(count):
        c = k * step
        if family == "gaussian":
            made.append(f"t{k} = gaussian({c!r}, {0.5 * step!r})")
        elif family == "bell":
            made.append(f"t{k} = bell({c!r}, {0.5 * step!r}, 2)")
        elif family == "trapezoid":
            made.append(f"t{k} = trapezoid({c - step!r}, {c - 0.2 * step!r}, "
                        f"{c + 0.2 * step!r}, {c + step!r})")
        else:
            made.append(f"t{k} = triangle({c - step!r}, {c!r}, {c + step!r})")
    return made


def grid(inputs: int, terms: int, family: str, conjunction: str, first_order: bool) -> str:
    """Every combination of terms: terms ** inputs rules."""
    names = [f"x{i}" for i in range(inputs)]
    lines = ["terms level on [0, 1]:", *(f"    {t}" for t in _terms(family, terms)),
             f"input {', '.join(names)} : level", "output y : weighted_average, default 0",
             f"and = {conjunction}"]
    for r, combo in enumerate(itertools.product(range(terms), repeat=inputs)):
        cond = " and ".join(f"{n} is t{k}" for n, k in zip(names, combo, strict=True))
        z = f"{r % 7 - 3} + {' + '.join(f'{(r + i) % 5 - 2} * {n}' for i, n in enumerate(names))}" \
            if first_order else f"{(r * 37) % 11 - 5}"
        lines.append(f"if {cond} then y = {z}")
    return "\n".join(lines) + "\n"


def sparse(inputs: int, terms: int, rules: int, seed: int = 0) -> str:
    """Rules of 2-4 random propositions over mixed families, min and max."""
    rng = np.random.default_rng(seed)
    families = ["gaussian", "triangle", "trapezoid", "bell"]
    lines = []
    for i in range(inputs):
        lines += [f"input x{i} on [0, 1]:",
                  *(f"    {t}" for t in _terms(families[i % 4], terms))]
    lines += ["output y : weighted_average, default 0", "and = min", "or = max"]
    for _ in range(rules):
        chosen = rng.choice(inputs, size=int(rng.integers(2, 5)), replace=False)
        cond = " and ".join(f"x{i} is t{rng.integers(terms)}" for i in chosen)
        lines.append(f"if {cond} then y = {rng.integers(-5, 6)}")
    return "\n".join(lines) + "\n"


TIPPER = """input service on [0, 10]:
    poor = triangle(0, 0, 5)
    good = triangle(0, 5, 10)
    excellent = triangle(5, 10, 10)
input food on [0, 10]:
    rancid = triangle(0, 0, 5)
    delicious = triangle(5, 10, 10)
output tip : weighted_average, default 0
and = min
or = max
if service is poor or food is rancid then tip = 5
if service is good then tip = 15
if service is excellent or food is delicious then tip = 25
"""

FIRST_ORDER = """input a, b, c on [0, 1]:
    low = gaussian(0, 0.3)
    mid = trapezoid(0.1, 0.4, 0.6, 0.9)
    high = gaussian(1, 0.3)
output y : weighted_average, default 0
and = product
if a is low and b is low then y = 1 + 2 * a - b
if a is mid and c is high then y = -1 + a + 3 * c
if b is high or c is low then y = 0.5 * b - 2 * c
if a is high and b is mid and c is mid then y = 2 - a
if a is very low and c is somewhat high then y = 3 * c
"""


MAMDANI = ROOT / "tests" / "fuzzyrules" / "conformance" / "pyfuzzylite" / "mamdani" / "matlab" \
    / "tipper.fll"


def matrix() -> dict[str, str]:
    """Shape name -> rule text."""
    import fuzzyrules

    return {
        "reward (4 in, 34 rules, gaussian, product)":
            (ROOT / "robot" / "rulebases" / "reward.rules").read_text(),
        "tipper (2 in, 3 rules, triangle, min/max)": TIPPER,
        "first order (3 in, 5 rules)": FIRST_ORDER,
        "grid (5 in x 3 terms, 243 rules, triangle, min)": grid(5, 3, "triangle", "min", False),
        "grid product (5 in x 3 terms, 243 rules, triangle)": grid(5, 3, "triangle", "product",
                                                                   False),
        "sparse (8 in x 7 terms, 1,000 rules, mixed, min)": sparse(8, 7, 1000),
        "Mamdani tipper (2 in, 3 rules, centroid, 1,000 divisions)":
            str(fuzzyrules.load(MAMDANI)),
    }


def reward_reference() -> Callable[[np.ndarray], np.ndarray]:
    """The reward as a hand-written fused numba loop: 8 exps per point, since equally spaced
    centres factor as exp(-50 x^2) * exp(25 x)^k * exp(-3.125 k^2)."""
    import numba

    import fuzzyrules

    rb = fuzzyrules.load(ROOT / "robot" / "rulebases" / "reward.rules")
    index = {"zero": 0, "small": 1, "medium": 2, "big": 3, "very_big": 4}
    terms = np.array([[index[p.term] for p in r.antecedent.operands]  # type: ignore[union-attr]
                      for r in rb.rules], dtype=np.int64)
    values = np.array([r.consequents[0].value.constant for r in rb.rules])  # type: ignore[union-attr]
    scale = np.exp(-3.125 * np.arange(5.0) ** 2)

    @numba.njit(cache=True, nogil=True)
    def kernel(x: np.ndarray, terms: np.ndarray, values: np.ndarray, scale: np.ndarray,
               out: np.ndarray) -> None:
        mu = np.empty((4, 5))
        for j in range(x.shape[1]):
            for i in range(4):
                v = min(max(x[i, j], 0.0), 1.0)
                base, ratio = np.exp(-50.0 * v * v), np.exp(25.0 * v)
                for k in range(5):
                    mu[i, k] = base * scale[k]
                    base *= ratio
            num = 0.0
            den = 0.0
            for r in range(terms.shape[0]):
                w = mu[0, terms[r, 0]] * mu[1, terms[r, 1]] * mu[2, terms[r, 2]] * \
                    mu[3, terms[r, 3]]
                num += w * values[r]
                den += w
            out[j] = num / den

    def evaluate(x: np.ndarray) -> np.ndarray:
        out = np.empty(x.shape[1])
        kernel(np.ascontiguousarray(x), terms, values, scale, out)
        return out

    return evaluate
