"""Progress of a bench on stderr: a tqdm bar on a terminal, one plain line per episode in a
log (a bar's carriage returns would make a log one long line)."""

from __future__ import annotations

import sys
import time
from types import TracebackType
from typing import TextIO

from tqdm import tqdm

__all__ = ["Progress"]


class Progress:
    """Episodes done of ``total``, their rate, the time left and how many failed."""

    def __init__(self, total: int, stream: TextIO | None = None) -> None:
        self.total, self.done, self.failed = total, 0, 0
        self.stream = stream or sys.stderr
        self._start = time.monotonic()
        self._bar = tqdm(total=total, unit="episode", file=self.stream, dynamic_ncols=True) \
            if self.stream.isatty() else None

    def update(self, scenario: str, planner: str, error: str) -> None:
        """One more episode finished (``error`` is empty when it ran to its end)."""
        self.done += 1
        self.failed += bool(error)
        if self._bar is not None:
            self._bar.set_postfix_str(f"failed {self.failed}, last {scenario} / {planner}")
            self._bar.update(1)
            return
        elapsed = time.monotonic() - self._start
        left = elapsed / self.done * (self.total - self.done)
        print(f"[{self.done}/{self.total}] {scenario} / {planner}: "
              f"{'failed: ' + error if error else 'done'} ({self.failed} failed, "
              f"{self.done / elapsed if elapsed else 0:.2f} episodes/s, {left:.0f} s left)",
              file=self.stream, flush=True)

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 trace: TracebackType | None) -> None:
        if self._bar is not None:
            self._bar.close()
