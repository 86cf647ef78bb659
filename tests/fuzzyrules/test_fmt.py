"""`fuzzyrules fmt` and `formatter.format_text`: the canonical form, comments kept in place,
idempotence, the language reference's examples, and the command's in-place, --check and stdin
modes. The shipped files and generated texts are in test_properties."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

import fuzzyrules
from fuzzyrules.errors import FuzzyRulesError, RuleBaseError
from fuzzyrules.language import formatter
from fuzzyrules.language.formatter import format_text
from fuzzyrules.lint.linter import lint_text
from tests.conftest import ROOT, run_cli

MESSY = (
    "   # leading comment, indented\n\n\n\n"
    "system   demo   # the system\n"
    "const  A=1+(2*3)   # arithmetic\n"
    "const B = ((A)) ^ 2\n\n\n"
    "terms level on [ 0 , 1 ] :  # noqa: FR311 -- a reason\n"
    "  # the low end\n"
    "\tlow = ramp( 0.4, 0 )\n\n"
    "        high = ramp(0.6,1)   # trailing\n"
    "# a comment before the input\n"
    "input x, z : level\n"
    "input g[2,2] : level\n"
    "output y : weighted_average , default -1  # noqa: FR310\n"
    "and=product\n"
    "rule 1 : if (x is low and z is high) and not g[0, 1] is very high then \\\n"
    "     y = 2 * x + A with 0.5\n"
    "table t[ r , c ] : if g[r,c] is high then y = [   # cells\n"
    "  1 -22\n\n"
    "  # second row\n"
    "  +3.5   A  # last\n"
    "  # before the bracket\n"
    "   ]   with 0.25 # weight\n"
    "expect y(x=1, g=0) > y(x=0)   # ordered\n\n\n"
    "# trailing comment at the end\n"
)

CANONICAL = """\
# leading comment, indented

system demo  # the system
const A = 1 + 2 * 3  # arithmetic
const B = A ^ 2

terms level on [0, 1]:  # noqa: FR311 -- a reason
    # the low end
    low = ramp(0.4, 0)
    high = ramp(0.6, 1)  # trailing
# a comment before the input
input x, z : level
input g[2, 2] : level
output y : weighted_average, default -1  # noqa: FR310
and = product
rule 1: if (x is low and z is high) and not g[0, 1] is very high then y = 2 * x + A with 0.5
table t[r, c]: if g[r, c] is high then y = [  # cells
    1     -22
    # second row
    +3.5  A  # last
    # before the bracket
] with 0.25  # weight
expect y(x=1, g=0) > y(x=0)  # ordered

# trailing comment at the end
"""

def cli(*argv: str, stdin: str | None = None) -> tuple[int, str, str]:
    return run_cli("fmt", *argv, stdin=stdin)


# --- the canonical form ------------------------------------------------------------------


def test_the_canonical_form_keeps_every_comment_where_it_was() -> None:
    assert format_text(MESSY) == CANONICAL


def test_formatting_is_idempotent_and_keeps_the_meaning() -> None:
    assert format_text(CANONICAL) == CANONICAL
    assert fuzzyrules.loads(CANONICAL) == fuzzyrules.loads(MESSY)


def test_noqa_comments_stay_on_the_line_they_suppress() -> None:
    assert {"FR310", "FR311"} <= {d.code for d in lint_text(MESSY.replace("# noqa", "# no"))}
    found = [d.code for d in lint_text(MESSY)]
    assert not {"FR310", "FR311"} & set(found)
    assert [d.code for d in lint_text(CANONICAL)] == found


def test_windows_line_ends_are_kept_and_a_missing_final_newline_added() -> None:
    text = "const A = 1  # one\r\n\r\n\r\nconst B = 2"
    assert format_text(text) == "const A = 1  # one\r\n\r\nconst B = 2\r\n"
    assert format_text("const A = 1\r\n") == "const A = 1\r\n"  # nothing to rewrite
    assert format_text("") == "" and format_text("# only\n\n\n# comments") == \
        "# only\n\n# comments\n"


def test_a_comment_after_a_block_belongs_to_the_statement_after_it() -> None:
    text = "terms s on [0, 1]:\n    a = ramp(0, 1)\n# about x\ninput x : s\n"
    assert format_text(text) == text
    inside = "terms s on [0, 1]:\n    # about a\n    a = ramp(0, 1)\n\ninput x : s\n"
    assert format_text(inside) == inside


def test_every_example_of_the_language_reference_loads_and_is_formatted() -> None:
    text = (ROOT / "docs" / "dsl.md").read_text("utf-8")
    examples = re.findall(r"```rules\n(.*?)```", text, re.DOTALL)
    assert len(examples) >= 10
    for example in examples:
        fuzzyrules.loads(example)
        assert format_text(example) == example


def test_a_syntax_error_is_a_rule_base_error() -> None:
    with pytest.raises(RuleBaseError, match=r"t.rules:1:9: FR001"):
        format_text("const A 1\n", "t.rules")


def test_the_formatter_refuses_to_return_text_that_reads_differently(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(formatter, "_setting", lambda s: f"{s.key.name} = min")
    with pytest.raises(FuzzyRulesError, match="cannot format this file safely"):
        format_text("and = product\n", "t.rules")


def test_a_comment_the_parser_would_cut_short_is_never_lost() -> None:
    # syntax.py splits comment lines with str.splitlines, which also breaks at U+2028 and
    # cuts this comment short; the formatter notices and refuses rather than drop "two"
    text = "const A = 1  # one\u2028two\n"
    try:
        formatted = format_text(text)
    except FuzzyRulesError as exc:
        assert "cannot format this file safely" in str(exc)
    else:
        assert formatted == text


# --- the command -------------------------------------------------------------------------


def test_fmt_rewrites_only_the_files_that_change(tmp_path: Path) -> None:
    messy, clean = tmp_path / "messy.rules", tmp_path / "sub" / "clean.rules"
    clean.parent.mkdir()
    messy.write_text(MESSY, "utf-8")
    clean.write_text(CANONICAL, "utf-8")
    messy.chmod(0o640)
    os.utime(clean, (1, 1))
    assert cli(str(tmp_path)) == (0, "", f"reformatted {messy}\n1 file reformatted, 1 file "
                                         "already formatted.\n")
    assert messy.read_text("utf-8") == CANONICAL and messy.stat().st_mode & 0o777 == 0o640
    assert clean.stat().st_mtime == 1
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["clean.rules", "messy.rules", "sub"]


def test_fmt_check_lists_what_would_change_and_writes_nothing(tmp_path: Path) -> None:
    messy, clean = tmp_path / "a.rules", tmp_path / "b.rules"
    messy.write_text(MESSY, "utf-8")
    clean.write_text(CANONICAL, "utf-8")
    assert cli("--check", str(messy), str(clean)) == (
        1, f"{messy}\n", "1 file would be reformatted, 1 file already formatted.\n")
    assert messy.read_text("utf-8") == MESSY
    assert cli("--check", str(clean))[0] == 0


def test_fmt_reads_stdin_and_writes_stdout() -> None:
    assert cli("-", stdin=MESSY) == (0, CANONICAL, "")
    assert cli("--check", "-", stdin=MESSY) == (1, "-\n", "")
    assert cli("--check", "-", stdin=CANONICAL) == (0, "", "")


def test_fmt_reports_a_file_that_does_not_parse_and_leaves_it(tmp_path: Path) -> None:
    bad, good = tmp_path / "bad.rules", tmp_path / "good.rules"
    bad.write_text("const A 1\n", "utf-8")
    good.write_text("const  A = 1\n", "utf-8")
    code, out, err = cli(str(bad), str(good))
    assert (code, out) == (1, "")
    assert err.startswith(f"{bad}:1:9: FR001 expected '=', found number 1\n    1 | const A 1\n")
    assert err.endswith("1 file reformatted, 0 files already formatted, 1 file could not be "
                        "formatted.\n")
    assert bad.read_text("utf-8") == "const A 1\n" and good.read_text("utf-8") == "const A = 1\n"
    assert cli("-", stdin="const A 1\n")[2].startswith("<stdin>:1:9: FR001 ")


@pytest.mark.parametrize(("argv", "message"), [
    (["-", "x.rules"], "fuzzyrules fmt: error: '-' (stdin) cannot be combined with other "
                       "paths\n"),
])
def test_fmt_usage_errors(argv: list[str], message: str) -> None:
    assert cli(*argv) == (2, "", message)


def test_an_input_without_terms_keeps_its_form() -> None:
    text = ("input x on [0, 1]:\n    t = ramp(0, 1)\ninput gain on [0, 10]  # no terms\n"
            "output y : weighted_sum\nif x is t then y = 2 * gain\n")
    assert format_text(text) == text


def test_written_parentheses_after_not_are_kept_and_no_double_minus_is_printed() -> None:
    head = "input h on [0, 10]:\n    dry = triangle(0, 0, 5)\noutput y : weighted_average\n"
    kept = head + "if not (h is dry) then y = -(-1)\n"
    assert format_text(kept) == kept
    bare = head + "if not h is dry then y = 1\n"
    assert format_text(bare) == bare
    assert format_text(head + "if not ((h is dry)) then y = - -1\n").endswith(
        "if not (h is dry) then y = -(-1)\n")
