"""Whatever text or bytes a rule file holds, loading answers with a result or one
RuleBaseError with a real position; never another exception."""

from __future__ import annotations

import gc
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules import RuleBaseError
from tests.conftest import RULEBASES

SHIPPED = {p.name: p.read_text() for p in sorted(RULEBASES.glob("*.rules"))}
KEYWORDS = ["if", "then", "and", "or", "not", "is", "rule", "const", "terms", "input",
            "output", "table", "domain", "expect", "block", "with", "on", "deg", "(", ")", "[",
            "]", ":", ",", "=", "\\\n", "\n", "#", "...", "1e309", "-", "^", "very", "in",
            "increasing", "decreasing", "some", "fires", "everywhere"]


def answered(text: str) -> None:
    """Loading ``text`` succeeds or raises RuleBaseError at a real position."""
    try:
        fuzzyrules.loads(text, path="f.rules")
    except RuleBaseError as exc:
        lines = max(text.count("\n") + 1, 1)
        for d in exc.diagnostics:
            assert 1 <= d.line <= lines + 1 and d.column >= 1, d
            assert d.code.startswith("FR") and d.message
        assert exc.render(text)  # rendering never fails either


@given(st.text(max_size=400))
def test_random_text(text: str) -> None:
    answered(text)


@given(st.lists(st.sampled_from(KEYWORDS) | st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,6}|[0-9.]{1,5}",
                                                         fullmatch=True), max_size=60))
def test_random_token_soup(tokens: list[str]) -> None:
    answered(" ".join(tokens))


@st.composite
def mutations(draw: st.DrawFn) -> str:
    """A shipped rule file with characters, tokens or lines deleted, duplicated or swapped."""
    text = SHIPPED[draw(st.sampled_from(sorted(SHIPPED)))]
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["delete", "duplicate", "swap-lines", "insert"]))
        if not text:
            break
        i = draw(st.integers(0, len(text) - 1))
        j = min(len(text), i + draw(st.integers(1, 30)))
        if kind == "delete":
            text = text[:i] + text[j:]
        elif kind == "duplicate":
            text = text[:j] + text[i:j] + text[j:]
        elif kind == "insert":
            text = text[:i] + draw(st.sampled_from(KEYWORDS)) + text[i:]
        else:
            lines = text.splitlines(keepends=True)
            a, b = draw(st.integers(0, len(lines) - 1)), draw(st.integers(0, len(lines) - 1))
            lines[a], lines[b] = lines[b], lines[a]
            text = "".join(lines)
    return text


@settings(max_examples=150)
@given(mutations())
def test_mutated_shipped_rule_files(text: str) -> None:
    answered(text)


@given(st.binary(max_size=300))
def test_random_bytes_in_a_file(tmp_path_factory: pytest.TempPathFactory, data: bytes) -> None:
    path = tmp_path_factory.mktemp("bytes") / "f.rules"
    path.write_bytes(data)
    try:
        fuzzyrules.load(path)
    except RuleBaseError as exc:
        assert exc.line >= 1 and exc.column >= 1


@pytest.mark.parametrize(("text", "code"), [
    ("const A = " + "(" * 1000 + "1" + ")" * 1000 + "\n", "FR006"),
    ("const A = " + "1 + " * 5000 + "1\n", "FR006"),
    ("const A = " + "-" * 5000 + "1\n", "FR006"),
    ("input x on [0, 1]:\n    t = ramp(0, 1)\noutput y : weighted_sum\nif " + "not " * 3000
     + "x is t then y = 1\n", "FR006"),
    ("# " + "x" * 2_100_000 + "\n", "FR005"),
])
def test_deep_nesting_and_huge_input_are_refused(text: str, code: str) -> None:
    with pytest.raises(RuleBaseError) as info:
        fuzzyrules.loads(text)
    assert info.value.code == code


def _load_seconds(rules: int) -> float:
    """The best of three load times of a file with ``rules`` rules."""
    text = "input x on [0, 1]:\n    t = ramp(0, 1)\noutput y : weighted_average\n" + "".join(
        f"rule r{k}: if x is t then y = {k}\n" for k in range(rules))
    times = []
    for _ in range(3):
        gc.collect()
        gc.disable()  # a collection landing in one run only would skew the ratio
        try:
            start = time.perf_counter()
            loaded = fuzzyrules.loads(text)
            times.append(time.perf_counter() - start)
        finally:
            gc.enable()
        assert len(loaded.rules) == rules
    return min(times)


def test_load_time_grows_linearly_with_the_file() -> None:
    # A ratio measured in one run, not a wall-clock bound: linear growth gives 4, quadratic 16.
    assert _load_seconds(4000) / _load_seconds(1000) < 12


# --- the foreign formats ------------------------------------------------------------------

def _foreign_samples() -> dict[str, str]:
    """A real file of each foreign format: the shipped rule bases exported."""
    from fuzzyrules.formats import dumps

    samples = {}
    for extension in (".fll", ".fcl", ".fis"):
        for name, text in SHIPPED.items():
            try:
                samples[f"{name}{extension}"] = dumps(fuzzyrules.loads(text), extension)
            except fuzzyrules.FuzzyRulesError:  # e.g. .fis has no power() family
                continue
    return samples


FOREIGN = _foreign_samples()
FOREIGN_WORDS = ["Engine:", "InputVariable:", "OutputVariable:", "RuleBlock:", "term:", "rule:",
                 "range:", "enabled:", "lock-range:", "Triangle", "Linear", "Constant", "if",
                 "then", "is", "and", "FUNCTION_BLOCK", "VAR_INPUT", "END_VAR", "FUZZIFY",
                 "TERM", ":=", ";", "RULEBLOCK", "RULE", "DEFUZZIFY", "METHOD", "[System]",
                 "[Input1]", "[Output1]", "[Rules]", "NumInputs=", "MF1=", "'gaussmf',[",
                 "]", ",", "1 2, 1 (1) : 1", "\n", "nan", "-inf", "1e999"]


def answered_foreign(text: str, extension: str) -> None:
    from fuzzyrules.formats import reads

    try:
        reads(text, f"f{extension}")
    except RuleBaseError as exc:
        for d in exc.diagnostics:
            assert d.line >= 1 and d.column >= 1 and d.code.startswith("FR"), d


@st.composite
def foreign_mutations(draw: st.DrawFn) -> tuple[str, str]:
    name = draw(st.sampled_from(sorted(FOREIGN)))
    text = FOREIGN[name]
    for _ in range(draw(st.integers(1, 4))):
        if not text:
            break
        i = draw(st.integers(0, len(text) - 1))
        j = min(len(text), i + draw(st.integers(1, 20)))
        kind = draw(st.sampled_from(["delete", "duplicate", "insert"]))
        if kind == "delete":
            text = text[:i] + text[j:]
        elif kind == "duplicate":
            text = text[:j] + text[i:j] + text[j:]
        else:
            text = text[:i] + draw(st.sampled_from(FOREIGN_WORDS)) + text[i:]
    return text, name[name.rindex("."):]


@settings(max_examples=150)
@given(foreign_mutations())
def test_mutated_foreign_files(case: tuple[str, str]) -> None:
    answered_foreign(*case)


@given(st.sampled_from([".fll", ".fcl", ".fis"]),
       st.lists(st.sampled_from(FOREIGN_WORDS) | st.text(max_size=8), max_size=40))
def test_foreign_token_soup(extension: str, tokens: list[str]) -> None:
    answered_foreign(" ".join(tokens), extension)


def test_every_foreign_sample_reads_back() -> None:
    from fuzzyrules.formats import reads

    assert {name[name.rindex("."):] for name in FOREIGN} == {".fll", ".fcl", ".fis"}
    for name, text in FOREIGN.items():
        assert reads(text, name).rules, name


# --- the whole pipeline ----------------------------------------------------------------------

def test_the_pipeline_survives_a_fixed_fuzzing_budget() -> None:
    """load -> compile -> evaluate -> explain -> fmt -> export on 400 mutated inputs of all
    four formats (`make fuzz` runs the same harness for half an hour)."""
    from tests.fuzzyrules.fuzz_harness import fuzz

    result = fuzz(400, seed=0)
    assert result.tried == 400
    assert not result.failures, "\n".join(f"{f.stage} at {f.where}: {f.error}\n{f.text!r}"
                                          for f in result.failures[:3])


def test_the_fuzzer_is_deterministic_for_a_seed() -> None:
    import random

    from tests.fuzzyrules.fuzz_harness import mutate

    text = SHIPPED["reward.rules"]
    runs = [[mutate(random.Random(7), text) for _ in range(3)] for _ in range(2)]
    assert runs[0] == runs[1] and len(set(runs[0])) == 1
