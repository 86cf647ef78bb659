"""What a type checker sees of the public API: `Engine.evaluate` says floats for scalars and
arrays for arrays, so misuse of a result is caught before it runs."""

from __future__ import annotations

from pathlib import Path

import pytest

api = pytest.importorskip("mypy.api")

SNIPPET = '''
import numpy as np
import fuzzyrules

engine = fuzzyrules.load("r.rules").compile()
reveal_type(engine.evaluate(x=0.5))
reveal_type(engine.evaluate(x=np.zeros(3)))
reveal_type(engine.inputs)
ok: float = engine.evaluate(x=0.5)["y"] + 1.0
wrong: str = engine.evaluate(x=0.5)["y"]
also_wrong: float = engine.evaluate(x=np.zeros(3))["y"]
'''


def test_mypy_sees_scalar_and_array_results_apart(tmp_path: Path) -> None:
    (tmp_path / "snippet.py").write_text(SNIPPET)
    out, _, code = api.run(["--strict", "--no-error-summary", "--cache-dir",
                            str(tmp_path / "cache"), str(tmp_path / "snippet.py")])
    lines = [line.split(": ", 1)[1] for line in out.splitlines()]
    assert code == 1
    assert lines[0] == 'note: Revealed type is "dict[str, float]"'
    assert lines[1].startswith('note: Revealed type is "dict[str, float | numpy.ndarray[')
    assert lines[2] == 'note: Revealed type is "tuple[str, ...]"'
    assert lines[3].startswith('error: Incompatible types in assignment (expression has type '
                               '"float", variable has type "str")')
    assert lines[4].startswith('error: Incompatible types in assignment (expression has type '
                               '"float | ndarray[')
    assert len(lines) == 5
