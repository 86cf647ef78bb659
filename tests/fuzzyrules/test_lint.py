"""`fuzzyrules lint`: golden cases for every code, the checks, noqa, selection, formats, exit
codes, folders, the shipped rule bases, and coverage gaps against a dense ground truth."""

from __future__ import annotations

import dataclasses
import itertools
import json
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from fuzzyrules import Diagnostic, loads
from fuzzyrules.analysis.coverage import grid_domain
from fuzzyrules.codes import CODES
from fuzzyrules.lint.docs import GENERATED_EXAMPLES, render
from fuzzyrules.lint.docs import main as docs_main
from fuzzyrules.lint.linter import LintOptions, lint_file, lint_paths, lint_text
from fuzzyrules.lint.registry import CHECKS
from tests.conftest import ROOT, RULEBASES, run_cli

CASES = Path(__file__).parent / "cases"
DOCS = ROOT / "docs" / "lint-codes.md"
LINT_CODES = [c.code for c in CODES.values() if c.when in ("load", "lint")]

LEVEL = "terms level on [0, 1]:\n    low = ramp(1, 0)\n    high = ramp(0, 1)\n"
BASE = LEVEL + "input x, z : level\noutput y : weighted_average, default 0\n"
CLEAN = BASE + "if x is low then y = 0\nif x is high and z is any then y = 1\n"


def cli(*argv: str) -> tuple[int, str, str]:
    return run_cli("lint", *argv)


def check(source: str, *expected: str, **options: object) -> None:
    """Lint ``source`` and compare every finding, ``line:col: CODE message``, in order."""
    found = lint_text(source, "t.rules", LintOptions(**options))  # type: ignore[arg-type]
    assert [f"{d.line}:{d.column}: {d.code} {d.message}" for d in found] == list(expected)


# --- golden cases ------------------------------------------------------------------------


@pytest.mark.parametrize("case", sorted(CASES.glob("*.rules")), ids=lambda p: p.stem)
def test_golden_case(case: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(CASES)
    code, out, _ = cli(case.name)
    assert code == 1
    assert out == case.with_suffix(".txt").read_text("utf-8")
    found = re.findall(rf"^{re.escape(case.name)}:\d+:\d+: (FR\d+) ", out, re.MULTILINE)
    assert found and set(found) == {case.name.split("_")[0]}


def test_generated_cases(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("binary.rules").write_bytes(b"const A = 1\0")
    Path("latin.rules").write_bytes(b"const A = 1\n# caf\xe9\n")
    found = {"FR000": lint_file("binary.rules").diagnostics,
             "FR004": lint_file("latin.rules").diagnostics,
             "FR005": tuple(lint_text("#" * 2_000_001))}
    assert {code: [str(d) for d in ds] for code, ds in found.items()} == {
        code: [said] for code, (_, said) in GENERATED_EXAMPLES.items()}


def test_every_code_has_a_case_a_check_and_a_docs_entry() -> None:
    cased = {p.name.split("_")[0] for p in CASES.glob("*.rules")} | set(GENERATED_EXAMPLES)
    assert cased == set(LINT_CODES)
    assert set(CHECKS) == {c.code for c in CODES.values() if c.when == "lint"}
    assert all(CHECKS[c].doc.count("\n\n") >= 1 for c in CHECKS)  # what it finds; why; fix
    docs = DOCS.read_text("utf-8")
    for code in LINT_CODES:
        assert f"\n### {code} {CODES[code].name}\n" in docs


def test_the_committed_docs_are_up_to_date(tmp_path: Path) -> None:
    assert DOCS.read_text("utf-8") == render(CASES), \
        "run: python -m fuzzyrules.lint.docs tests/fuzzyrules/cases docs/lint-codes.md"
    assert docs_main([str(CASES), str(DOCS), "--check"]) == 0
    stale = tmp_path / "lint-codes.md"
    assert docs_main([str(CASES), str(stale), "--check"]) == 1 and not stale.exists()
    assert docs_main([str(CASES), str(stale)]) == 0 and stale.read_text("utf-8") == render(CASES)


def test_the_pre_commit_hook_lints_rule_files() -> None:
    yaml = pytest.importorskip("yaml")
    [hook] = yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text("utf-8"))
    assert (hook["id"], hook["entry"], hook["language"]) == (
        "fuzzyrules-lint", "fuzzyrules lint", "python")
    assert re.search(hook["files"], "robot/rulebases/reward.rules")
    assert not re.search(hook["files"], "notes.rules.txt")


# --- the shipped rule bases --------------------------------------------------------------


def test_the_shipped_rule_bases_lint_clean() -> None:
    assert cli(str(RULEBASES)) == (0, "", "")


@pytest.mark.parametrize(("name", "codes"), [
    ("reward", ["FR311"]), ("heading", ["FR310"])])
def test_each_noqa_of_the_shipped_rule_bases_is_needed(name: str, codes: list[str]) -> None:
    text = (RULEBASES / f"{name}.rules").read_text("utf-8")
    assert [d.code for d in lint_text(text.replace("# noqa", "# (no)"))] == codes


def test_reward_keeps_above_its_own_stated_coverage() -> None:
    text = (RULEBASES / "reward.rules").read_text("utf-8")
    assert "expect coverage >= 0.0015" in text
    assert lint_text(text, options=LintOptions(select=("FR310",))) == []
    # with the default threshold instead, Table 5's gap at evenly mixed cells shows
    stated = text.replace("expect coverage >= 0.0015", "")
    [gap] = lint_text(stated, options=LintOptions(select=("FR310",)))
    assert gap.message == ("coverage gap: the strongest rule for 'reward' fires at only 0.00193 "
                           "at obstacle=0.25, danger=0.25, free=0.25, target=0.25, below the "
                           "threshold 0.01")


# --- the checks --------------------------------------------------------------------------


def test_a_clean_file_has_no_findings() -> None:
    check(CLEAN)


def test_conditions_compare_as_sets_with_not_folded_into_hedges() -> None:
    check(BASE + "if x is low and z is high then y = 0\nif x is high or z is low then y = 1\n"
                 "if (z is high and x is low) and z is high then y = 0\n"
                 "if not x is high then y = 1\nif x is not high then y = 1\n",
          "8:1: FR401 duplicate rule: rule at line 8 repeats rule at line 6",
          "10:1: FR401 duplicate rule: rule at line 10 repeats rule at line 9")


def test_conflicts_name_both_rules_and_only_the_outputs_that_differ() -> None:
    check(LEVEL + "input x : level\noutput y : weighted_average, default 0\n"
                  "output w : weighted_sum, default 0\n"
                  "rule a: if x is low then y = 0 and w = 2\nrule b: if x is high then y = 1\n"
                  "rule c: if x is low then w = 2 and y = 2 * x\n",
          "9:1: FR402 conflict: rule a and rule c have the same condition but assign different "
          "values (y = 0 and y = 2 * x)", select=("FR4",))


def test_rules_with_different_outputs_or_blocks_do_not_conflict() -> None:
    check(LEVEL + "input x, z : level\noutput y : weighted_average, default 0\n"
                  "output w : weighted_average, default 0\n"
                  "if x is low then y = 0\nif x is high then y = 1\n"
                  "if x is low then w = 0\nif x is high then w = 1\n"
                  "if x is high and z is low then y = 0\n"
                  "block strict: and = product\nif x is high and z is low then y = 1\n",
          select=("FR401", "FR402"))


def test_subsumption_needs_the_same_values_and_no_more_weight() -> None:
    check(BASE + "rule 1: if x is low then y = 0\nrule 2: if x is high then y = 1 with 0.5\n"
                 "rule 3: if x is high and z is low then y = 1\n"
                 "rule 4: if x is high and z is high then y = 1 with 0.5\n"
                 "rule 5: if x is low and z is any then y = 0\n",
          "9:1: FR403 subsumed rule: rule 4 narrows rule 2 (adding 'z is high') and assigns "
          "the same values", "10:1: FR401 duplicate rule: rule 5 repeats rule 1")


def test_x_is_any_always_holds() -> None:
    check(BASE + "rule 1: if x is any then y = 0.5\nrule 2: if z is low then y = 0.5\n",
          "7:1: FR403 subsumed rule: rule 2 narrows rule 1 (adding 'z is low') and assigns the "
          "same values", select=("FR4",))


def test_unused_declarations() -> None:
    check("const K = 2\nconst UNUSED = 1\nconst TOL = 0.1\nconst D = K\n"
          "terms spare on [0, 1]:\n    a = ramp(0, 1)\n" + LEVEL +
          "input x : level\ninput cell[2, 2] : level\ninput t on [0, D]:\n    c = ramp(0, 1)\n"
          "output y : weighted_average, default 0\n"
          "if x is low then y = K * x\nif x is high then y = 1\nexpect y(x=1) == 1 within TOL\n",
          "2:7: FR122 unused constant 'UNUSED'",
          "5:7: FR123 unused term set 'spare': no input or output uses it",
          "11:7: FR120 unused input array 'cell': no rule reads it",
          "12:7: FR120 unused input 't': no rule reads it")


def test_an_input_array_is_used_when_any_element_is() -> None:
    check(LEVEL + "const ROW = 1\ninput cell[2, 2] : level\noutput y : weighted_sum, default 0\n"
                  "if cell[ROW, 0] is low then y = 0\nif cell[ROW, 0] is high then y = 1\n",
          select=("FR12",))


def test_table_labels_count_as_uses_of_their_constants() -> None:
    check("const P_UP = 1\nconst P_DOWN = -1\nconst Z = 0\n"
          "terms fraction on [0, 1]:\n    present = ramp(0, 1)\n"
          "input cell[1, 2] : fraction\noutput y : weighted_sum, default 0\n"
          "table t[row, col] labels P: if cell[row, col] is present then y = [\n"
          "    UP DOWN\n]\ntable t[row, col]: if cell[row, col] is present then y = [\n"
          "    Z Z\n]\n",
          "11:7: FR130 duplicate rule id 't[0,0]': first used at line 9", select=("FR1",))


def test_coverage_is_per_output_and_follows_the_stated_threshold() -> None:
    text = (LEVEL + "input x : level\noutput y : weighted_average, default 0\n"
            "output w : weighted_sum, default 1\n"
            "if x is low then y = 0\nif x is high then y = 1\nif x is high then w = 1\n")
    check(text, "6:8: FR310 coverage gap: no rule for 'w' fires at x=0, below the threshold 0.01")
    check(text + "expect coverage >= 0\n")
    check(text, "5:8: FR310 coverage gap: the strongest rule for 'y' fires at only 0.5 at x=0.5, "
                "below the threshold 0.6",
          "6:8: FR310 coverage gap: no rule for 'w' fires at x=0, below the threshold 0.6",
          coverage_threshold=0.6)


@pytest.mark.parametrize("declared", ["weighted_sum, default 0", "weighted_average, default nan",
                                      "weighted_average, default 0, hold"])
def test_an_output_that_declares_what_a_gap_means_has_no_coverage_finding(
        declared: str) -> None:
    # no rule fires at x = 0, where the declaration says what the output is
    text = LEVEL + f"input x : level\noutput w : {declared}\nif x is high then w = 1\n"
    check(text, select=("FR3",))
    check(text.replace(declared, "weighted_sum, default 0.5"),
          "5:8: FR310 coverage gap: no rule for 'w' fires at x=0, below the threshold 0.01",
          select=("FR3",))


def test_epsilon_completeness_and_similarity_of_inline_terms() -> None:
    text = ("input x on [0, 10]:\n    low = triangle(0, 2, 4)\n    high = triangle(6, 8, 10)\n"
            "    top = triangle(6, 8, 10.2)\noutput y : weighted_average, default 0\n"
            "if x is low then y = 0\nif x is high then y = 1\nif x is top then y = 2\n")
    check(text, "1:7: FR311 input 'x' is not 0.5-complete: at 0 its best term, 'low', reaches "
                "only 0", "4:5: FR312 terms 'high' and 'top' of input 'x' are nearly "
                "indistinguishable (similarity 0.957 > 0.95)",
          select=("FR31",), epsilon=0.5, coverage_threshold=0)


# --- noqa, select, ignore ----------------------------------------------------------------


NOISY = LEVEL.replace("ramp(0, 1)\n", "ramp(0, 1)\n    twin = ramp(0, 1){}\n") + (
    "input x : level\noutput y : weighted_average, default 0\n"
    "if x is low then y = 0\nif x is high then y = 1\n")


@pytest.mark.parametrize(("comment", "left"), [
    ("", ["FR121", "FR312"]),
    ("  # noqa", []),
    ("  # NOQA:FR121", ["FR312"]),
    ("  # noqa: FR3 -- kept for the FLL export", ["FR121"]),
    ("  # keep it for now # noqa: FR121, FR312", []),
    ("  # noqa: see FR121", []),  # no code right after the colon: every code, like flake8
    ("  # noqa: FR4", ["FR121", "FR312"]),
])
def test_noqa_suppresses_the_codes_of_its_line(comment: str, left: list[str]) -> None:
    assert [d.code for d in lint_text(NOISY.format(comment))] == left


def test_noqa_cannot_hide_a_load_error_or_another_line() -> None:
    check(CLEAN + "if x is hihg then y = 1  # noqa\n",
          "8:9: FR101 unknown term 'hihg' of input 'x' (did you mean 'high'?)")
    check(CLEAN.replace("default 0", "default 0  # noqa") + "const UNUSED = 1\n",
          "8:7: FR122 unused constant 'UNUSED'")


@pytest.mark.parametrize(("select", "ignore", "reported"), [
    ((), (), True), (("FR3",), (), True), (("FR31",), (), True), (("FR1",), (), False),
    ((), ("FR3",), False), ((), ("FR311",), True), (("FR312",), ("FR3",), True),
    (("FR3",), ("FR31",), False), (("FR31",), ("FR31",), False),
])
def test_select_and_ignore_prefixes(select: tuple[str, ...], ignore: tuple[str, ...],
                                    reported: bool) -> None:
    assert LintOptions(select=select, ignore=ignore).enabled("FR312") is reported


def test_select_and_ignore_on_the_command_line(tmp_path: Path) -> None:
    path = tmp_path / "noisy.rules"
    path.write_text(NOISY.format(""))
    assert cli(str(path), "--select", "FR3", "--no-source")[1].count(": FR") == 1
    assert cli(str(path), "--ignore", "fr121,FR312")[0] == 0
    assert cli(str(path), "--select", "FR121", "--select", "FR312")[1].count(": FR") == 2


# --- output formats and exit codes -------------------------------------------------------


@pytest.fixture
def noisy(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> str:
    monkeypatch.chdir(tmp_path)
    Path("noisy.rules").write_text(NOISY.format(""))
    Path("clean.rules").write_text(CLEAN)
    return "noisy.rules"


def test_text_format_with_and_without_source(noisy: str) -> None:
    code, out, err = cli(".")
    assert code == 1 and err == "Found 2 problems in 1 of 2 files.\n"
    assert out.splitlines()[:3] == [
        "noisy.rules:4:5: FR121 unused term 'twin' of term set 'level': no rule uses it",
        "    4 |     twin = ramp(0, 1)",
        "      |     ^~~~"]
    _, out, _ = cli(noisy, "--no-source")
    assert [line.split(" ")[1] for line in out.splitlines()] == ["FR121", "FR312"]


def test_json_format(noisy: str) -> None:
    code, out, err = cli(".", "--format", "json")
    assert (code, err) == (1, "")
    doc = json.loads(out)
    assert doc["version"] == 1
    keys = [f.name for f in dataclasses.fields(Diagnostic)]
    assert all(list(d) == keys for d in doc["diagnostics"])
    first = doc["diagnostics"][0]
    assert first["path"] == "noisy.rules" and first["severity"] == "warning"
    assert (first["line"], first["column"], first["end_column"]) == (4, 5, 9)
    assert doc["summary"] == {"files": 2, "files_with_diagnostics": 1, "diagnostics": 2,
                              "by_severity": {"warning": 2},
                              "by_code": {"FR121": 1, "FR312": 1}}


def test_sarif_format(noisy: str) -> None:
    code, out, _ = cli(noisy, "--format", "sarif")
    assert code == 1
    log = json.loads(out)
    assert log["version"] == "2.1.0" and "sarif-2.1.0" in log["$schema"]
    [run] = log["runs"]
    rules = run["tool"]["driver"]["rules"]
    assert [r["id"] for r in rules] == LINT_CODES
    assert all(r["shortDescription"]["text"] and r["defaultConfiguration"]["level"]
               in ("error", "warning", "note") for r in rules)
    results = run["results"]
    assert [r["ruleId"] for r in results] == ["FR121", "FR312"]
    assert all(rules[r["ruleIndex"]]["id"] == r["ruleId"] for r in results)
    location = results[0]["locations"][0]["physicalLocation"]
    assert location["artifactLocation"]["uri"] == "noisy.rules"
    assert location["region"] == {"startLine": 4, "startColumn": 5, "endLine": 4,
                                  "endColumn": 9}
    assert results[0]["level"] == "warning" and "twin" in results[0]["message"]["text"]


@pytest.mark.parametrize(("argv", "message"), [
    (["clean.rules", "--select", "FX1"], "--select: no lint code starts with 'FX1'"),
    (["clean.rules", "--coverage-threshold", "2"], "--coverage-threshold must lie in [0, 1]"),
    (["clean.rules", "--samples", "0"], "--samples must lie in [1, 1000000]"),
    (["clean.rules", "--epsilon", "0"], "--epsilon must lie in (0, 1]"),
    (["clean.rules", "--format", "xml"], "invalid choice: 'xml'"),
    ([], "the following arguments are required: PATH"),
])
def test_usage_errors_exit_2(noisy: str, argv: list[str], message: str) -> None:
    code, out, err = cli(*argv)
    assert (code, out) == (2, "")
    assert message in err and "Traceback" not in err


def test_exit_codes_for_clean_files_and_findings(noisy: str) -> None:
    assert cli("clean.rules") == (0, "", "")
    assert cli("clean.rules", noisy)[0] == 1


def test_folders_recurse_sorted_and_skip_hidden_folders(tmp_path: Path) -> None:
    for name in ("b/inner.rules", "a.rules", ".hidden/x.rules", "b/notes.txt"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text("const UNUSED = 1\n")
    reports = lint_paths([str(tmp_path / "b"), str(tmp_path)])
    assert [Path(r.path).relative_to(tmp_path).as_posix() for r in reports] == [
        "a.rules", "b/inner.rules"]
    assert all([d.code for d in r.diagnostics] == ["FR125", "FR122"] for r in reports)
    (tmp_path / "empty").mkdir()
    assert cli(str(tmp_path / "empty")) == (0, "", "fuzzyrules lint: no *.rules files found\n")


def test_a_file_that_does_not_load_reports_all_its_errors_and_nothing_else() -> None:
    check("const UNUSED = 1\n" + CLEAN + "if x is hihg then y = 1\nif w is low then y = 1\n",
          "9:9: FR101 unknown term 'hihg' of input 'x' (did you mean 'high'?)",
          "10:4: FR102 unknown input 'w'")


# --- the grid and the coverage property --------------------------------------------------


def test_the_grid_is_full_in_few_dimensions_and_aligned_in_many() -> None:
    rb = loads(BASE + "if x is low then y = 0\n")
    assert grid_domain(rb, 10_000).shape == (2, 100 * 100)
    heading = loads((RULEBASES / "heading.rules").read_text("utf-8"))
    aligned = grid_domain(heading, 1000)
    assert aligned.shape == (25, 1000) and np.ptp(aligned, axis=0).max() == 0
    reward = loads((RULEBASES / "reward.rules").read_text("utf-8"))
    lattice = grid_domain(reward, 2000)
    assert np.allclose(lattice.sum(axis=0), 1) and lattice.min() >= 0
    assert any(np.allclose(p, 0.25) for p in lattice.T)  # the evenly mixed cell


EIGHTHS = st.integers(-2, 10)  # membership parameters k/8: every slope is at most 8


@st.composite
def rule_bases(draw: st.DrawFn) -> tuple[str, list[list[tuple[float, ...]]], list[tuple[
        int | None, ...]], str]:
    n = draw(st.integers(1, 2))
    terms = []
    for _ in range(n):
        count = draw(st.integers(1, 3))
        terms.append([tuple(k / 8 for k in sorted(draw(st.lists(
            EIGHTHS, min_size=size, max_size=size, unique=True))))
            for size in draw(st.lists(st.sampled_from([3, 4]), min_size=count,
                                      max_size=count))])
    choices = [c for c in itertools.product(*([None, *range(len(t))] for t in terms))
               if any(i is not None for i in c)]
    rules = sorted(draw(st.sets(st.sampled_from(choices), min_size=1)), key=str)
    conjunction = draw(st.sampled_from(["min", "product"]))
    lines = []
    for i, ts in enumerate(terms):
        lines.append(f"input x{i} on [0, 1]:")
        for j, p in enumerate(ts):
            family = "triangle" if len(p) == 3 else "trapezoid"
            lines.append(f"    t{j} = {family}({', '.join(map(repr, p))})")
    lines += ["output y : weighted_average, default 0", f"and = {conjunction}"]
    for rule in rules:
        condition = " and ".join(f"x{i} is t{j}" for i, j in enumerate(rule) if j is not None)
        lines.append(f"if {condition} then y = 1")
    return "\n".join(lines) + "\n", terms, rules, conjunction


def _membership(x: np.ndarray, p: tuple[float, ...]) -> np.ndarray:
    rising = (x - p[0]) / (p[1] - p[0])
    falling = (p[-1] - x) / (p[-1] - p[-2])
    return np.clip(np.minimum(rising, falling), 0.0, 1.0)


MARGIN = 0.1  # > the largest error of either grid: slope 16 x half a step of 1/140 or 1/300


@given(rule_bases(), st.sampled_from([0.05, 0.25, 0.45, 0.65, 0.85]))
def test_a_coverage_gap_is_reported_exactly_when_a_dense_grid_finds_one(
        system: tuple[str, list[list[tuple[float, ...]]], list[tuple[int | None, ...]], str],
        threshold: float) -> None:
    text, terms, rules, conjunction = system
    axis = np.linspace(0.0, 1.0, 301 if len(terms) == 2 else 3001)
    grid = np.meshgrid(*([axis] * len(terms)), indexing="ij")
    best = np.zeros(grid[0].shape)
    for rule in rules:
        degrees = [_membership(grid[i], terms[i][j]) for i, j in enumerate(rule) if j is not None]
        fold = np.minimum if conjunction == "min" else np.multiply
        strength = degrees[0]
        for d in degrees[1:]:
            strength = fold(strength, d)
        best = np.maximum(best, strength)
    weakest = float(best.min())
    assume(abs(weakest - threshold) > MARGIN)
    found = lint_text(text, options=LintOptions(coverage_threshold=threshold, select=("FR310",)))
    assert bool(found) == (weakest < threshold), (weakest, found)


@pytest.mark.parametrize(("comment", "reported"), [
    ("# noqa: FR999", ["FR999"]), ("# noqa: FR3, FR31", []), ("# noqa", []),
    ("# noqa: FR310, FR77", ["FR77"]), ("# a note that mentions noqa-free text", []),
    ("# noqa: fr999 -- FR999 was a typo", ["FR999"]),  # lower case, named again in the prose
])
def test_a_noqa_code_that_names_no_code_is_reported(comment: str, reported: list[str]) -> None:
    text = ("input x on [0, 1]:\n    low = ramp(1, 0)\n    high = ramp(0, 1)\n"
            "output y : weighted_average\nrule 1: if x is low then y = 0\n"
            f"rule 2: if x is high then y = 1  {comment}\n")
    found = [d for d in lint_text(text) if d.code == "FR131"]
    assert [d.message.split("'")[1].removeprefix("# noqa: ") for d in found] == reported
    # the comment starts at column 34, after the 31 characters of the rule and two spaces
    assert all((d.line, d.column) == (6, 34 + comment.upper().index(c))
               for d, c in zip(found, reported, strict=True))


@pytest.mark.parametrize(("formula", "fails"), [
    ("sqrt(x - 0.5)", True),           # no root below 0.5, where 'high' fires from 0 on
    ("sqrt(max(x - 0.5, 0))", False),  # the hint's fix
    ("log(x)", False),                 # -inf only at x = 0, where 'high' is 0: never used
    ("log(x - 0.5)", True),            # no value below 0.5, where 'high' fires
    ("1 / (x - 2)", False),            # its pole lies outside the universe
])
def test_a_formula_without_a_value_where_its_rule_fires_is_found(formula: str,
                                                                 fails: bool) -> None:
    text = LEVEL + f"input x : level\noutput y : weighted_average, default 0\n" \
                   f"if x is low then y = 0\nif x is high then y = {formula}\n"
    found = [d for d in lint_text(text, options=LintOptions(select=("FR313",)))]
    assert bool(found) == fails, found
