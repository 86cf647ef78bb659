"""YAML read safely and said precisely: `CheckedLoader`, the one loader of the robot's files
(scenarios and settings), and flat settings mappings whose keys keep their line, for files
that must say where a mistake is (``my.yaml:3: unknown key 'gard'``).

PyYAML's constructed dicts forget where each key was; composing the node tree first keeps it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

__all__ = ["MAX_SETTINGS_BYTES", "CheckedLoader", "Setting", "SettingsError", "invalid_yaml",
           "load_settings", "loads_settings"]

MAX_SETTINGS_BYTES = 64 * 1024
MAX_DEPTH = 32  # YAML nesting; a scenario needs 4, and PyYAML recurses once per level
MAX_NUMBER_CHARS = 100  # an integer's digits; int() refuses more than 4300


class CheckedLoader(yaml.SafeLoader):
    """`yaml.SafeLoader` that also refuses, at their line, what PyYAML lets through or fails on
    without one: a mapping key given twice (PyYAML keeps the last), nesting deeper than
    `MAX_DEPTH` (a RecursionError) and integers longer than `MAX_NUMBER_CHARS`."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: yaml.Node | None,
                     index: int | yaml.Node | None) -> yaml.Node | None:
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                # types-PyYAML leaves Parser.peek_event unannotated
                raise yaml.composer.ComposerError(
                    None, None, f"nested more than {MAX_DEPTH} levels deep",
                    self.peek_event().start_mark)  # type: ignore[no-untyped-call]
            # types-PyYAML says int: PyYAML also passes None (the root, a key) and a key node
            # (that key's value)
            return super().compose_node(parent, index)  # type: ignore[arg-type]
        finally:
            self._depth -= 1

    def construct_mapping(self, node: yaml.MappingNode,
                          deep: bool = False) -> dict[Any, Any]:
        first: dict[Any, int] = {}
        for key_node, _ in node.value:
            if isinstance(key_node, yaml.ScalarNode) and key_node.tag != "tag:yaml.org,2002:merge":
                key = self.construct_object(key_node)
                if key in first:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"duplicate key {key!r} (first on line {first[key]})",
                        key_node.start_mark)
                first[key] = key_node.start_mark.line + 1
        return super().construct_mapping(node, deep)

    def construct_yaml_int(self, node: yaml.ScalarNode) -> int:
        if len(node.value) > MAX_NUMBER_CHARS:
            raise yaml.constructor.ConstructorError(
                None, None, f"a number of {len(node.value)} characters (at most "
                            f"{MAX_NUMBER_CHARS})", node.start_mark)
        return super().construct_yaml_int(node)


CheckedLoader.add_constructor("tag:yaml.org,2002:int", CheckedLoader.construct_yaml_int)


def invalid_yaml(exc: yaml.YAMLError, source: str, *, column: bool = False) -> str:
    """``source:line[:column]: invalid YAML: problem``, where PyYAML knows the place."""
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        where = source if mark is None else f"{source}:{mark.line + 1}" + (
            f":{mark.column + 1}" if column else "")
        return f"{where}: invalid YAML: {exc.problem or exc.context}"
    return f"{source}: invalid YAML: {exc}"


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
        node = yaml.compose(text, Loader=CheckedLoader)
        if node is None:
            return {}
        if not isinstance(node, yaml.MappingNode):
            raise SettingsError(f"{source}:{node.start_mark.line + 1}: expected a mapping of "
                                "settings (key: value lines)")
        loader = CheckedLoader("")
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
    except yaml.YAMLError as exc:
        raise SettingsError(invalid_yaml(exc, source)) from None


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
