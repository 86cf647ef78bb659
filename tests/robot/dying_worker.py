"""A bench worker function for tests: importable by spawned worker processes."""

from __future__ import annotations

import os
from typing import Any


def die_on_fig06(job: Any) -> dict[str, Any]:
    """Kill the worker process outright on fig06's scenario; a plain row for the others."""
    if job.scenario.name.startswith("fig06"):
        os._exit(3)  # no exception, no cleanup: as the out-of-memory killer would
    return {"scenario": job.scenario.name, "planner": job.planner, "error": ""}
