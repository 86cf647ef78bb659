"""``python -m fuzzyrules``: the console script, for environments without it on PATH."""

from .cli import run

run()
