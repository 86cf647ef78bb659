"""The library as a Python user meets it: pickling, names, reprs, explanations, loading from
anything file-like, the errors to catch, and rule bases built in code."""

from __future__ import annotations

import copy
import io
import math
import pickle
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import model as m
from tests.conftest import RULEBASES

REWARD = RULEBASES / "reward.rules"
TIP = """\
system tip
input service on [0, 10]:
    poor = triangle(0, 0, 10)
    good = triangle(0, 10, 10)
output tip : weighted_average
rule 1: if service is poor then tip = 5
rule 2: if service is good then tip = 25
"""


def test_an_engine_pickles_and_deep_copies_to_the_same_results() -> None:
    engine = fuzzyrules.load(REWARD).compile()
    point = {"obstacle": 0.1, "danger": 0.0, "free": 0.9, "target": 0.0}
    for again in (pickle.loads(pickle.dumps(engine)), copy.deepcopy(engine)):
        assert again.rule_base == engine.rule_base
        assert again.evaluate(**point) == engine.evaluate(**point)
    rule_base = fuzzyrules.load(REWARD)
    assert pickle.loads(pickle.dumps(rule_base)) == rule_base == copy.deepcopy(rule_base)


def test_python_m_fuzzyrules_runs_the_cli() -> None:
    done = subprocess.run([sys.executable, "-m", "fuzzyrules", "--version"],
                          capture_output=True, text=True, check=False)
    assert (done.returncode, done.stdout.strip()) == (0, f"fuzzyrules {fuzzyrules.__version__}")


def test_a_rule_is_its_text_and_a_rule_base_repr_is_one_line() -> None:
    rb = fuzzyrules.loads(TIP)
    assert [str(r) for r in rb.rules] == TIP.splitlines()[-2:]  # as written in the file
    # the example: reward.rules declares 4 inputs, 1 output and rules 1 to 34
    assert repr(fuzzyrules.load(REWARD)) == "<RuleBase 'reward': 4 inputs, 1 output, 34 rules>"


def test_variables_are_a_tuple_in_order_and_a_mapping_by_name() -> None:
    rb = fuzzyrules.load(REWARD)
    assert [v.name for v in rb.inputs] == ["obstacle", "danger", "free", "target"]
    assert rb.inputs[1] is rb.inputs["danger"] and rb.outputs["reward"].name == "reward"
    assert "free" in rb.inputs and rb.inputs[2] in rb.inputs and "speed" not in rb.inputs
    assert rb.inputs.keys() == ("obstacle", "danger", "free", "target")
    assert rb.inputs.get("speed") is None and isinstance(rb.inputs, tuple)
    with pytest.raises(KeyError, match="speed"):
        rb.inputs["speed"]


def test_explain_gives_each_proposition_its_degree() -> None:
    explanation = fuzzyrules.load(REWARD).compile().explain(
        obstacle=0.1, danger=0.0, free=0.9, target=0.0)
    strongest = explanation.fired()[0]
    degrees = {f"{p.variable} is {p.term}": mu for p, mu in strongest.propositions}
    # obstacle's `zero` is gaussian(0, 0.1): one sigma away, exp(-1/2)
    assert degrees["obstacle is zero"] == pytest.approx(math.exp(-0.5))
    # the reward's `and` is the product, so the strength is the product of the degrees
    assert strongest.strength == pytest.approx(math.prod(degrees.values()))
    text = str(explanation)
    assert text.startswith("reward = ") and f"obstacle is zero: {math.exp(-0.5):.6g}" in text


def test_load_reads_paths_open_files_and_package_resources(tmp_path: Path) -> None:
    expected = fuzzyrules.loads(TIP)
    (tmp_path / "tip.rules").write_text(TIP)
    with zipfile.ZipFile(tmp_path / "data.zip", "w") as archive:
        archive.writestr("pkg/tip.rules", TIP)
    resource = zipfile.Path(tmp_path / "data.zip", "pkg/tip.rules")  # a Traversable, no path
    with open(tmp_path / "tip.rules", "rb") as binary:
        sources = [tmp_path / "tip.rules", str(tmp_path / "tip.rules"), io.StringIO(TIP),
                   binary, resource]
        for source in sources:
            assert fuzzyrules.load(source) == expected
    assert fuzzyrules.load(resource).path.endswith("tip.rules")


def test_a_missing_file_is_both_file_not_found_and_a_rule_base_error(tmp_path: Path) -> None:
    for catch in (FileNotFoundError, fuzzyrules.RuleBaseError, fuzzyrules.FuzzyRulesError):
        with pytest.raises(catch) as caught:
            fuzzyrules.load(tmp_path / "missing.rules")
    error = caught.value
    assert isinstance(error, fuzzyrules.RuleFileNotFoundError)
    assert error.filename == str(tmp_path / "missing.rules") and error.code == "FR000"
    assert str(error).endswith("missing.rules:1:1: FR000 no such file")
    assert pickle.loads(pickle.dumps(error)).filename == error.filename


def test_export_error_is_public_and_a_value_error() -> None:
    rb = fuzzyrules.loads("input x on [0, 1]:\n  a = power(2)\noutput y : weighted_average\n"
                          "if x is a then y = 1")
    with pytest.raises(fuzzyrules.ExportError) as caught:
        fuzzyrules.formats.dumps(rb, ".fis")  # MATLAB has no power family
    assert isinstance(caught.value, ValueError)
    assert isinstance(caught.value, fuzzyrules.FuzzyRulesError)


def test_a_rule_base_built_from_model_nodes_round_trips_through_dump(tmp_path: Path) -> None:
    service = m.InputVariable("service", m.Universe(0.0, 10.0), (
        m.Term("poor", "triangle", (0.0, 0.0, 10.0)),
        m.Term("good", "triangle", (0.0, 10.0, 10.0))))
    rb = fuzzyrules.RuleBase(
        name="tip", inputs=(service,),
        outputs=(m.OutputVariable("tip", "weighted_average"),),
        rules=(m.Rule(m.Proposition("service", "poor"), (m.Assignment("tip", m.Linear(5.0)),),
                      id="1"),
               m.Rule(m.Proposition("service", "good"), (m.Assignment("tip", m.Linear(25.0)),),
                      id="2")))
    # at 2.5 poor is 0.75 and good 0.25: (0.75 * 5 + 0.25 * 25) / 1
    assert rb.compile().evaluate(service=2.5) == {"tip": pytest.approx(10.0)}
    assert rb == fuzzyrules.loads(TIP)  # the same rule base as the written file
    fuzzyrules.dump(rb, tmp_path / "tip.rules")
    assert fuzzyrules.load(tmp_path / "tip.rules") == rb


def test_hold_carries_within_one_array_not_across_calls() -> None:
    """docs/library.md: the engine keeps no state between calls, by choice."""
    engine = fuzzyrules.loads("input x on [0, 10]:\n    low = triangle(0, 0, 5)\n"
                              "output y : weighted_average, default nan, hold\n"
                              "if x is low then y = 1 + x\n").compile()
    # at x = 1 only `low` fires: y = 1 + 1; at 7 and 8 nothing fires and the 2 is held
    assert engine.evaluate(x=np.array([1.0, 7.0, 8.0]))["y"].tolist() == [2.0, 2.0, 2.0]
    assert engine.evaluate(x=1.0) == {"y": 2.0}
    assert math.isnan(engine.evaluate(x=7.0)["y"])  # a new call: nothing before it to hold


def test_loading_rule_text_imports_neither_fitting_nor_the_other_formats() -> None:
    # A fresh process: what `import fuzzyrules` and a `.rules` load bring in, while `fit`
    # and the FLL reader still come when asked for.
    script = (
        "import sys, fuzzyrules\n"
        f"fuzzyrules.load({str(RULEBASES / 'reward.rules')!r}).compile(backend='numpy')\n"
        "lazy = ('fuzzyrules.fitting', 'fuzzyrules.formats')\n"
        "print(sorted(m for m in lazy if m in sys.modules))\n"
        "print(fuzzyrules.fit.__module__, fuzzyrules.genfis.__module__)\n"
        "fuzzyrules.loads('input x on [0, 1]:\\n  a = ramp(0, 1)\\noutput y : weighted_average\\n"
        "if x is a then y = 1\\n')\n"
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         check=True).stdout.splitlines()
    assert out == ["[]", "fuzzyrules.fitting.fit fuzzyrules.fitting.genfis"]
    with pytest.raises(AttributeError, match="no attribute 'fitt'"):
        fuzzyrules.fitt  # noqa: B018


def test_the_extensions_load_hands_to_formats_are_the_other_formats() -> None:
    from fuzzyrules import formats
    from fuzzyrules.loading import FOREIGN_EXTENSIONS

    assert set(FOREIGN_EXTENSIONS) == set(formats.FORMATS) - {".rules"}
