"""Flat YAML mappings whose keys keep their line, for settings files that must say where a
mistake is (``my.yaml:3: unknown key 'gard'``).

PyYAML's constructed dicts forget where each key was; composing the node tree first keeps it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

__all__ = ["MAX_SETTINGS_BYTES", "Setting", "SettingsError", "load_settings", "loads_settings"]

MAX_SETTINGS_BYTES = 64 * 1024


class SettingsError(ValueError):
    """A settings file that cannot be used: ``source:line: what``."""


@dataclass(frozen=True)
class Setting:
    """One key's value and the line (1-based) where the key is written."""

    value: Any
    line: int


def loads_settings(text: str, source: str = "<string>") -> dict[str, Setting]:
    """The top-level mapping of ``text``, each value with its key's line. An empty document is
    an empty mapping; anything else but a mapping of string keys is refused."""
    if len(text) > MAX_SETTINGS_BYTES:
        raise SettingsError(f"{source}: more than {MAX_SETTINGS_BYTES} characters")
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        if node is None:
            return {}
        if not isinstance(node, yaml.MappingNode):
            raise SettingsError(f"{source}:{node.start_mark.line + 1}: expected a mapping of "
                                "settings (key: value lines)")
        loader = yaml.SafeLoader("")
        found: dict[str, Setting] = {}
        for key_node, value_node in node.value:
            line = key_node.start_mark.line + 1
            key = loader.construct_object(key_node, deep=True)
            if not isinstance(key, str):
                raise SettingsError(f"{source}:{line}: expected a name as the key, "
                                    f"found {key!r}")
            if key in found:
                raise SettingsError(f"{source}:{line}: {key!r} given twice (first on line "
                                    f"{found[key].line})")
            found[key] = Setting(loader.construct_object(value_node, deep=True), line)
        return found
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"{source}:{mark.line + 1}" if mark else source
        raise SettingsError(f"{where}: invalid YAML: {exc.problem or exc.context}") from None
    except yaml.YAMLError as exc:
        raise SettingsError(f"{source}: invalid YAML: {exc}") from None
    except RecursionError:  # PyYAML recurses once per level of nesting
        raise SettingsError(f"{source}: nested too deeply to be a settings file") from None


def load_settings(path: str | Path) -> dict[str, Setting]:
    """`loads_settings` of a file, refusing one too large to be a settings file."""
    path = Path(path)
    try:
        if path.stat().st_size > MAX_SETTINGS_BYTES:
            raise SettingsError(f"{path}: more than {MAX_SETTINGS_BYTES} bytes")
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SettingsError(f"{path}: cannot read the file: {exc}") from None
    return loads_settings(text, str(path))
