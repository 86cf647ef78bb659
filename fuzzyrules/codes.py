"""Every diagnostic code, with a stable name and a one-line summary. Codes are never renumbered.

Families: FR0xx reading and syntax; FR1xx names and references; FR2xx parameters and universes;
FR3xx coverage, expectations and the no-rule-fired policy; FR4xx style and redundancy; FR5xx
values given to an engine at call time. Load errors (FR0xx-FR2xx and FR302-FR303) come from
`load`; the linter adds its own checks (see `lint.py`) and reports load errors as diagnostics;
`fuzzyrules check` adds the results of evaluating a file's ``expect`` lines.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["CODES", "Code"]


@dataclass(frozen=True)
class Code:
    code: str
    name: str
    summary: str
    when: str  # "load", "lint", "check" or "call"


def _codes(when: str, *rows: tuple[str, str, str]) -> dict[str, Code]:
    return {code: Code(code, name, summary, when) for code, name, summary in rows}


CODES: dict[str, Code] = {
    **_codes(
        "load",
        ("FR000", "unreadable-file", "the file is missing, a directory, binary or too large"),
        ("FR001", "syntax-error", "a token the grammar does not allow here"),
        ("FR002", "unexpected-character", "a character that starts no token"),
        ("FR003", "unexpected-end", "the file ends inside a statement"),
        ("FR004", "not-utf8", "the file is not UTF-8 text"),
        ("FR005", "file-too-large", "more text than the parser accepts"),
        ("FR006", "nesting-too-deep", "parentheses or operators nested deeper than the parser "
                                      "accepts"),
        ("FR101", "unknown-term", "a term the input or output does not have"),
        ("FR102", "unknown-input", "a name that is not an input where an input is needed"),
        ("FR103", "unknown-name", "a name that is neither a constant nor an input"),
        ("FR104", "unknown-output", "a name that is not an output where an output is needed"),
        ("FR105", "unknown-term-set", "a `terms` set that was never declared"),
        ("FR106", "unknown-family", "a membership family the library does not have"),
        ("FR107", "unknown-hedge", "a hedge the library does not have"),
        ("FR108", "unknown-choice", "an unknown operator, defuzzifier, domain or option"),
        ("FR109", "unknown-function", "a function the expression language does not have"),
        ("FR110", "duplicate-name", "a name declared twice, or given twice"),
        ("FR111", "reserved-word", "a keyword used as a name"),
        ("FR112", "repeated-declaration", "a setting or option given more than once"),
        ("FR201", "wrong-arity", "a family or function given the wrong number of parameters"),
        ("FR202", "invalid-parameter", "a parameter, index or table shape that cannot be used"),
        ("FR203", "invalid-universe", "an empty or inverted universe, or one a domain excludes"),
        ("FR204", "arithmetic-error", "an expression with no finite value (division by zero)"),
        ("FR205", "weight-out-of-range", "a rule weight outside [0, 1]"),
        ("FR206", "output-order", "a consequent that uses its own or a later output"),
        ("FR207", "invalid-option", "an option with a missing or invalid value"),
        ("FR302", "expectation-without-output", "an `expect` line that calls no output"),
        ("FR303", "expectation-input-missing", "an `expect` call leaves out an input that "
                                               "cannot default to 0"),
    ),
    **_codes(
        "lint",
        ("FR120", "unused-input", "an input or input array that no rule reads"),
        ("FR121", "unused-term", "a term of an input that no rule tests"),
        ("FR122", "unused-constant", "a constant that nothing refers to"),
        ("FR123", "unused-term-set", "a `terms` set that no input or output uses"),
        ("FR124", "output-never-assigned", "an output that no rule assigns"),
        ("FR125", "empty-rule-base", "a rule base with no rules (or no outputs): it computes "
                                     "nothing"),
        ("FR130", "duplicate-rule-id", "two rules with the same id"),
        ("FR131", "unknown-noqa-code", "a `# noqa:` comment naming a code that does not exist"),
        ("FR310", "coverage-gap", "points of the domain where no rule for an output fires enough"),
        ("FR311", "not-epsilon-complete", "a stretch of a universe where no term reaches epsilon"),
        ("FR312", "indistinguishable-terms", "two terms of a set that nearly coincide"),
        ("FR313", "formula-can-fail", "a formula consequent with no value where its rule "
                                      "fires"),
        ("FR401", "duplicate-rule", "a rule that repeats another"),
        ("FR402", "conflicting-rules", "two rules with the same condition and different values"),
        ("FR403", "subsumed-rule", "a rule whose condition only narrows another with the same "
                                   "values"),
        ("FR404", "dead-rule", "a rule with weight 0"),
        ("FR405", "read-before-concluded", "a condition on an output term that no earlier "
                                           "rule concludes: its degree is always 0"),
    ),
    **_codes(
        "check",
        ("FR320", "expectation-failed", "an `expect` line that does not hold"),
    ),
    **_codes(
        "call",
        ("FR301", "no-rule-fired", "no rule fired for an output that has no default"),
        ("FR304", "nan-output", "a consequent formula gave NaN for an output that does not "
                                "declare 'default nan'"),
        ("FR501", "missing-input", "an input was not given"),
        ("FR502", "unknown-input-name", "a value was given for an input that does not exist"),
        ("FR503", "non-finite-input", "an input is NaN or infinite"),
        ("FR504", "shape-mismatch", "input shapes do not broadcast"),
        ("FR505", "input-outside-universe", "a value outside an input declared 'outside error'"),
        ("FR506", "non-numeric-input", "an input that is not an array of real numbers"),
        ("FR507", "not-a-number", "command-line text that is not a number"),
        ("FR508", "unreadable-data", "a data file that cannot be read"),
    ),
}
