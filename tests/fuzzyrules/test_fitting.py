"""Fitting TS rule bases from data: least squares, the hybrid rule, genfis, the files written,
bad data, and a reduced form of Jang's Mackey-Glass experiment."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules.fitting import (
    DataError,
    FitError,
    fit,
    genfis,
    mackey_glass,
    mackey_glass_windows,
    read_csv,
)
from fuzzyrules.fitting.genfis import subtractive_centres
from fuzzyrules.fitting.least_squares import normalised, regressors
from fuzzyrules.fitting.premises import Premises
from tests.conftest import run_cli

# A first-order TS system whose consequents the data is made of: least squares over the same
# premises must give them back (the design matrix has full rank on 300 random points).
TRUE = """\
# a two-input surface
input a on [-2, 2]:
    low = gaussian(-2, 1.2)
    mid = gaussian(0, 1.2)   # the centre
    high = gaussian(2, 1.2)
input b on [0, 1]:
    small = bell(0, 0.5, 2)
    large = bell(1, 0.5, 2)
output y : weighted_average
and = product

rule 1: if a is low and b is small then y = 1.5 * a - 2 * b + 0.25
rule 2: if a is low and b is large then y = -0.5 * a + 1 * b - 1
rule 3: if a is mid and b is small then y = 2 * a + 0.5 * b + 3   # steep
rule 4: if a is mid and b is large then y = 0.1 * a - 0.7 * b
rule 5: if a is high and b is small then y = -1 * a + 4 * b + 0.5
rule 6: if a is high and b is large then y = 0.3 * a + 0.3 * b - 2
"""


def _points(n: int = 300, seed: int = 1) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {"a": rng.uniform(-2, 2, n), "b": rng.uniform(0, 1, n)}


def _consequents(rb: fuzzyrules.RuleBase) -> np.ndarray:
    return np.array([[r.consequents[0].value.constant,  # type: ignore[union-attr]
                      r.consequents[0].value.coefficient("a"),  # type: ignore[union-attr]
                      r.consequents[0].value.coefficient("b")]  # type: ignore[union-attr]
                     for r in rb.rules])


def _zeroed(text: str) -> fuzzyrules.RuleBase:
    """TRUE with every consequent replaced by 0 * a + 0 * b: the structure, no answer."""
    lines = [line.split(" then ")[0] + " then y = 0 * a + 0 * b" if line.startswith("rule")
             else line for line in text.splitlines()]
    return fuzzyrules.loads("\n".join(lines) + "\n")


def test_global_least_squares_recovers_the_consequents_the_data_came_from() -> None:
    truth = fuzzyrules.loads(TRUE)
    data = _points()
    data["y"] = truth.compile().evaluate(**data)["y"]
    result = fit(_zeroed(TRUE), data)
    np.testing.assert_allclose(_consequents(result.rule_base), _consequents(truth), atol=1e-9)
    assert result.train_rmse["y"] < 1e-9


def test_local_least_squares_gives_every_rule_a_linear_target_itself() -> None:
    # y = 0.5 a - 3 b + 2 everywhere: each rule's weighted fit has zero residual at that plane
    data = _points()
    data["y"] = 0.5 * data["a"] - 3 * data["b"] + 2
    result = fit(_zeroed(TRUE), data, method="local")
    np.testing.assert_allclose(_consequents(result.rule_base),
                               np.tile([2.0, 0.5, -3.0], (6, 1)), atol=1e-9)


def test_local_fits_worse_than_global_on_a_curved_target() -> None:
    data = _points()
    data["y"] = np.sin(2 * data["a"]) * data["b"]
    errors = {m: fit(_zeroed(TRUE), data, method=m).train_rmse["y"] for m in ("lsq", "local")}
    assert errors["lsq"] < errors["local"]  # global minimises exactly this error


def test_ridge_shrinks_the_consequents_as_it_grows() -> None:
    data = _points()
    data["y"] = np.sin(2 * data["a"]) * data["b"]
    norms = [float(np.linalg.norm(_consequents(fit(_zeroed(TRUE), data, ridge=r).rule_base)))
             for r in (0.0, 0.1, 10.0)]
    assert norms[0] > norms[1] > norms[2]


def test_zero_order_writes_constants() -> None:
    data = _points()
    data["y"] = data["a"] + data["b"]
    result = fit(_zeroed(TRUE), data, order=0)
    assert all(r.consequents[0].value.is_constant  # type: ignore[union-attr]
               for r in result.rule_base.rules)


def test_the_fitted_file_keeps_comments_and_says_how_it_was_made() -> None:
    truth = fuzzyrules.loads(TRUE)
    data = _points()
    data["y"] = truth.compile().evaluate(**data)["y"] + 0.01 * np.cos(7 * data["a"])
    result = fit(fuzzyrules.loads(TRUE, path="surface.rules"), data, validation=0.25)
    text = result.text
    for comment in ("# a two-input surface", "# the centre", "# steep"):
        assert comment in text
    header = [line for line in text.splitlines() if line.startswith("# fit: ")]
    assert header[0] == "# fit: data: <data>, 225 training rows, 75 validation rows"
    assert "global least squares" in header[1]
    assert header[2].startswith("# fit: RMSE y: training ")
    assert result.rows == (225, 75)
    # the errors stated are those of the file as written, to the stated precision
    again = fuzzyrules.loads(text).compile().evaluate(a=data["a"][:225], b=data["b"][:225])
    written = math.sqrt(np.mean((again["y"] - data["y"][:225]) ** 2))
    assert f"training {written:.4g}" in header[2]
    # fitting the fitted file again replaces its header rather than stacking a second one
    refit = fit(result.rule_base, data)
    assert refit.text.count("# fit: data:") == 1


def test_numbers_are_rounded_but_reproduce_the_fit() -> None:
    data = _points()
    data["y"] = np.sin(2 * data["a"]) * data["b"]
    result = fit(_zeroed(TRUE), data)
    assert result.digits == 6  # a noisy fit needs no more than the first try
    numbers = re.findall(r"[0-9]+\.?[0-9]*(?:e[+-]?[0-9]+)?",
                         " ".join(line.split(":", 1)[1] for line in result.text.splitlines()
                                  if line.startswith("rule")))
    assert max(len(n.split("e")[0].replace(".", "").lstrip("0")) for n in numbers) == 6


def test_premises_reproduce_the_engine_and_their_gradient_is_the_derivative() -> None:
    rb = fuzzyrules.loads(TRUE)
    data = _points(50)
    premises = Premises(rb, tuple(range(len(rb.rules))))
    x = premises.columns(data)
    np.testing.assert_allclose(premises.strengths(x), rb.compile().activations(**data),
                               rtol=1e-12)
    y = np.sin(data["a"])
    xa = regressors(x, True)
    consequents = np.random.default_rng(0).normal(size=(6, 3))

    def loss(v: np.ndarray) -> float:
        premises.assign(v)
        phi = normalised(premises.strengths(x), True)
        return 0.5 * float(np.sum(((phi * (consequents @ xa.T)).sum(0) - y) ** 2))

    v0 = premises.vector()
    premises.assign(v0)
    w = premises.strengths(x)
    f = consequents @ xa.T
    y_hat = (normalised(w, True) * f).sum(0)
    analytic = premises.gradient(x, (y_hat - y) * (f - y_hat) / w.sum(0))
    numeric = np.array([(loss(v0 + d) - loss(v0 - d)) / 2e-6
                        for d in np.eye(len(v0)) * 1e-6])
    np.testing.assert_allclose(analytic, numeric, rtol=1e-5, atol=1e-8)


def test_hybrid_beats_least_squares_alone_and_stops_early() -> None:
    rng = np.random.default_rng(3)
    data = {"a": rng.uniform(-2, 2, 400), "b": rng.uniform(0, 1, 400)}
    data["y"] = np.sin(2 * data["a"]) * data["b"]
    base = _zeroed(TRUE)
    start = fit(base, data, validation=0.25)
    tuned = fit(base, data, method="hybrid", epochs=40, validation=0.25)
    assert tuned.train_rmse["y"] < 0.8 * start.train_rmse["y"]
    assert tuned.history[0].train_rmse == pytest.approx(start.train_rmse["y"], rel=1e-3)
    assert tuned.validation_rmse is not None and start.validation_rmse is not None
    assert tuned.validation_rmse["y"] < start.validation_rmse["y"]
    early = fit(base, data, method="hybrid", epochs=400, validation=0.25, patience=3, step=0.5)
    assert len(early.history) < 400
    assert early.kept == min(range(1, len(early.history) + 1),
                             key=lambda k: early.history[k - 1].validation_rmse or 0.0)


def test_hybrid_needs_at_least_one_epoch() -> None:
    data = {**_points(), "y": _points()["a"]}
    with pytest.raises(ValueError, match="epochs and patience must be at least 1, not 0"):
        fit(_zeroed(TRUE), data, method="hybrid", epochs=0)
    with pytest.raises(ValueError, match="not 5 and 0"):
        fit(_zeroed(TRUE), data, method="hybrid", epochs=5, patience=0)


def test_hybrid_fits_one_output_at_a_time_naming_them() -> None:
    two = TRUE.replace("output y : weighted_average", "output y : weighted_average\n"
                       "output w : weighted_average") + "if a is low then w = 0\n"
    data = {**_points(), "y": _points()["a"], "w": _points()["b"]}
    with pytest.raises(FitError, match=r"one output at a time \(as MATLAB's anfis\); name "
                                       r"one of y, w \(--output NAME, outputs=\[NAME\]\)"):
        fit(fuzzyrules.loads(two), data, method="hybrid", epochs=2)
    fitted = fit(fuzzyrules.loads(two), data, method="hybrid", epochs=2, outputs=["w"])
    assert set(fitted.train_rmse) == {"w"}


def test_hybrid_refuses_what_it_cannot_differentiate() -> None:
    text = TRUE.replace("rule 6: if a is high and b is large",
                        "rule 6: if a is high or b is large")
    with pytest.raises(FitError, match=r"<string>:\d+:1: rule 6: cannot tune its premises"):
        fit(fuzzyrules.loads(text), {**_points(), "y": np.zeros(300) + _points()["a"]},
            method="hybrid", epochs=2)


def test_genfis_grid_covers_the_range_and_fits_a_sampled_surface() -> None:
    rng = np.random.default_rng(5)
    data = {"x": rng.uniform(-3, 3, 600), "v": rng.uniform(-1, 1, 600)}
    data["z"] = np.sin(data["x"]) * data["v"]
    result = genfis(data, ["x", "v"], "z", terms=3)
    rb = result.rule_base
    assert len(rb.rules) == 9 and rb.conjunction == "product"
    x_terms = rb.inputs["x"].terms
    assert [t.name for t in x_terms] == ["low", "medium", "high"]
    low, high = rb.inputs["x"].universe.low, rb.inputs["x"].universe.high
    assert low <= data["x"].min() and high >= data["x"].max()
    assert [t.params[0] for t in x_terms] == pytest.approx([low, (low + high) / 2, high])
    # neighbours cross at 0.5 halfway between their centres
    middle = (x_terms[0].params[0] + x_terms[1].params[0]) / 2
    assert math.exp(-(middle - x_terms[0].params[0]) ** 2 / (2 * x_terms[0].params[1] ** 2)) \
        == pytest.approx(0.5, abs=1e-5)
    # sin(x) y with 9 first-order rules: within 3% of the surface's range (measured 0.020)
    assert result.train_rmse["z"] < 0.03 * 2


def test_subtractive_clustering_finds_separated_clusters() -> None:
    rng = np.random.default_rng(2)
    centres = np.array([[0.1, 0.1], [0.9, 0.2], [0.5, 0.9]])
    points = np.vstack([c + 0.02 * rng.normal(size=(100, 2)) for c in centres])
    found = subtractive_centres(points, 0.3)
    assert len(found) == 3
    for c in centres:
        assert np.min(np.linalg.norm(found - c, axis=1)) < 0.05


def test_genfis_by_clustering_writes_one_rule_per_cluster() -> None:
    rng = np.random.default_rng(4)
    data = {"x": rng.uniform(0, 1, 300), "v": rng.uniform(0, 1, 300)}
    data["z"] = data["x"] * data["v"]
    result = genfis(data, ["x", "v"], "z", partition="subtractive", radius=0.5)
    n = len(result.rule_base.rules)
    assert 1 <= n < 9 and len(result.rule_base.inputs["x"].terms) == n
    assert result.train_rmse["z"] < 0.05


def test_mackey_glass_starts_as_the_pure_decay() -> None:
    # for t < tau the delayed term is 0: x(t) = 1.2 exp(-0.1 t), which RK4 at dt 0.1 follows
    x = mackey_glass(300)
    np.testing.assert_allclose(x[:18], 1.2 * np.exp(-0.1 * np.arange(18)), rtol=1e-9)
    assert x[118:].min() > 0.2 and x[118:].max() < 1.4  # the attractor's range


def test_mackey_glass_reduced() -> None:
    """Jang (1993) reports a checking NDEI of 0.007 (RMSE 0.0015) after 500 epochs, and the
    issue asks for 0.01 at full length (bench/mackey_glass.py: 0.0094). 20 epochs must reach
    0.012, which least squares alone on the initial grid (0.0146 here) does not."""
    x = mackey_glass(1123)
    train, check = mackey_glass_windows(118, 617, x), mackey_glass_windows(618, 1117, x)
    start = genfis(train, ["x_18", "x_12", "x_6", "x_0"], "x_next", terms=2, family="bell")
    assert len(start.rule_base.rules) == 16
    tuned = fit(start.rule_base, train, method="hybrid", epochs=20, validation=check)
    assert tuned.validation_rmse is not None
    ndei = tuned.validation_rmse["x_next"] / np.std(check["x_next"])
    first = tuned.history[0].validation_rmse
    assert first is not None and tuned.validation_rmse["x_next"] < first
    assert first / np.std(check["x_next"]) > 0.012 > ndei


# --- data errors -------------------------------------------------------------------------


@pytest.mark.parametrize(("csv", "message"), [
    ("a,b,y\n1,2,3\n2,abc,4\n", r"data.csv:3:2: column 'b': 'abc' is not a number"),
    ("a,b,y\n1,2,3\n2,nan,4\n", r"data.csv:3:2: column 'b' is nan"),
    ("a,b,y\n1,2,3\n2,3\n", r"data.csv:3: 2 cells, the header has 3"),
    ("a,a,y\n1,2,3\n", r"data.csv:1:2: column 'a' appears twice"),
    ("", r"data.csv: empty file"),
])
def test_bad_csv_cells_are_one_error_at_their_place(tmp_path: Path, csv: str,
                                                    message: str) -> None:
    path = tmp_path / "data.csv"
    path.write_text(csv)
    with pytest.raises(DataError, match=message.replace("data.csv", ".*data.csv")):
        read_csv(str(path))


def test_constant_and_missing_columns_are_errors(tmp_path: Path) -> None:
    path = tmp_path / "data.csv"
    data = _points(20)
    rows = [f"{a},{b},5" for a, b in zip(data["a"], data["b"], strict=True)]
    path.write_text("a,b,y\n" + "\n".join(rows) + "\n")
    with pytest.raises(DataError, match=r"data.csv:1:3: column 'y' is constant"):
        fit(_zeroed(TRUE), read_csv(str(path)))
    path.write_text("a,y\n1,2\n2,3\n")
    with pytest.raises(DataError, match=r"no column 'b' \(the columns are 'a', 'y'\)"):
        fit(_zeroed(TRUE), read_csv(str(path)))


def test_too_few_rows_for_the_parameters() -> None:
    data = _points(10)
    data["y"] = data["a"]
    with pytest.raises(DataError, match="10 training rows cannot determine the 18"):
        fit(_zeroed(TRUE), data)
    assert fit(_zeroed(TRUE), data, ridge=1e-3).train_rmse["y"] < 0.1  # a ridge decides it
    data = _points(20)
    data["y"] = data["a"]
    # 20 rows, 0.5 held out: 10 to train on, and the message says the split is a way out
    with pytest.raises(DataError, match="10 training rows cannot determine the 18 consequent "
                       r"parameters of 'y': give more rows, or a ridge, or hold out fewer "
                       "than 10 for validation"):
        fit(_zeroed(TRUE), data, validation=0.5)
    with pytest.raises(DataError, match=r"a validation fraction of 0\.99 leaves none of the 20 "
                       "rows to train on"):
        fit(_zeroed(TRUE), data, validation=0.99)


# --- the command line --------------------------------------------------------------------


def _write_data(path: Path, n: int = 200) -> None:
    data = _points(n)
    y = np.sin(2 * data["a"]) * data["b"]
    path.write_text("a,b,y\n" + "\n".join(f"{a!r},{b!r},{v!r}" for a, b, v in
                                          zip(data["a"], data["b"], y, strict=True)) + "\n")


def test_cli_fit_writes_the_fitted_file_with_progress(tmp_path: Path) -> None:
    base, data, out = tmp_path / "base.rules", tmp_path / "data.csv", tmp_path / "fitted.rules"
    base.write_text(TRUE)
    _write_data(data)
    code, _, err = run_cli("fit", str(base), str(data), "--out", str(out), "--method",
                           "hybrid", "--epochs", "5", "--validation", "0.2")
    assert code == 0, err
    assert [line.split(":")[0] for line in err.splitlines()[:5]] == \
        [f"epoch {k}/5" for k in range(1, 6)]
    assert f"wrote {out}: 6 rules, y RMSE " in err
    fitted = fuzzyrules.load(out)
    assert len(fitted.rules) == 6 and "# steep" in out.read_text()
    assert f"# fit: data: {data}, 160 training rows, 40 validation rows" in out.read_text()
    code, _, err = run_cli("fit", str(base), str(data), "--out", str(out))
    assert code == 2 and "exists: give --force" in err


def test_cli_fit_bad_data_is_one_line(tmp_path: Path) -> None:
    base, data = tmp_path / "base.rules", tmp_path / "data.csv"
    base.write_text(TRUE)
    data.write_text("a,b,y\n1,0.5,2\n1.5,x,3\n")
    code, out, err = run_cli("fit", str(base), str(data), "--out", str(tmp_path / "o.rules"))
    assert (code, out) == (1, "")
    assert err == f"{data}:3:2: error: column 'b': 'x' is not a number\n"
    assert not (tmp_path / "o.rules").exists()


@pytest.mark.parametrize("option", [["--ridge", "nan"], ["--step", "inf"], ["--step", "nan"]])
def test_cli_fit_refuses_numbers_that_are_not_finite(tmp_path: Path, option: list[str]) -> None:
    base, data = tmp_path / "base.rules", tmp_path / "data.csv"
    base.write_text(TRUE)
    data.write_text("a,b,y\n1,0.5,2\n1.5,1,3\n")
    code, _, err = run_cli("fit", str(base), str(data), "--out", str(tmp_path / "o.rules"),
                           *option)
    assert code == 2 and "--ridge must be a finite number >= 0 and --step a finite number > 0" \
        in err


def test_cli_genfis_then_fit(tmp_path: Path) -> None:
    data, base, out = tmp_path / "data.csv", tmp_path / "base.rules", tmp_path / "fit.rules"
    _write_data(data, 300)
    code, _, err = run_cli("genfis", str(data), "--inputs", "a,b", "--output", "y",
                           "--terms", "3", "--family", "bell", "--out", str(base))
    assert code == 0, err
    start = fuzzyrules.load(base)
    assert len(start.rules) == 9 and start.inputs["a"].terms[0].family == "bell"
    assert base.read_text().startswith("# fit: genfis: grid partition, 3 bell terms per input")
    code, _, err = run_cli("fit", str(base), str(data), "--out", str(out), "--method",
                           "hybrid", "--epochs", "10")
    assert code == 0, err
    assert out.read_text().count("# fit: genfis") == 0  # a new header for the new fit
    code, _, err = run_cli("genfis", str(data), "--inputs", "a,c", "--output", "y",
                           "--out", str(tmp_path / "x.rules"))
    assert code == 1 and "no column 'c'" in err
