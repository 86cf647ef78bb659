"""Input arrays from the command line and CSV headers: ``cell[0,1]=1``, ``cell[*]=0`` (every
element, whatever the rank), ``cell[2,*]=0.5`` (a row), or ``cell=0``, gathered into the array
`Engine.evaluate` takes. The more specific assignment wins whatever the order:
``cell[*]=0 cell[0,0]=1`` sets one element to 1 and the rest to 0."""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..engine.engine import Engine
from ..errors import InputError

__all__ = ["gather"]

_ELEMENT = re.compile(r"(?P<name>[^\[\]]+)\[(?P<index>[^\[\]]*)\]")

Index = tuple[int | None, ...]  # None is ``*``, every element along that axis


def gather(engine: Engine, values: Mapping[str, Any], batch: tuple[int, ...] = ()
           ) -> dict[str, Any]:
    """The keyword arguments of `engine.evaluate`: plain inputs as given, array elements
    assembled into arrays of shape ``batch + shape``. A value is a number or an array of shape
    ``batch`` (a CSV column). An element no assignment covers is FR501, one outside the
    array FR502."""
    shapes = {name: shape for name, shape in engine.input_shapes.items() if shape}
    found: dict[str, Any] = {}
    elements: dict[str, list[tuple[Index, Any]]] = {}
    for key, value in values.items():
        match = _ELEMENT.fullmatch(key.replace(" ", ""))
        if key in shapes:
            elements.setdefault(key, []).append(((None,) * len(shapes[key]), value))
        elif match and match["name"] in shapes:
            name = match["name"]
            elements.setdefault(name, []).append((_index(key, match["index"], shapes[name]),
                                                   value))
        else:
            found[key] = value
    for name, items in elements.items():
        found[name] = _assemble(name, shapes[name], items, batch)
    return found


def _index(key: str, text: str, shape: tuple[int, ...]) -> Index:
    if text == "*":
        return (None,) * len(shape)
    parts = text.split(",")
    if len(parts) != len(shape):
        raise InputError("FR502", f"unknown input '{key}': the array has "
                         f"{len(shape)} {'index' if len(shape) == 1 else 'indices'}, "
                         f"shape ({', '.join(map(str, shape))})")
    index: list[int | None] = []
    for part, size in zip(parts, shape, strict=True):
        if part == "*":
            index.append(None)
        elif part.isdigit() and int(part) < size:
            index.append(int(part))
        else:
            raise InputError("FR502", f"unknown input '{key}': indices run from 0 to one "
                             f"below the shape ({', '.join(map(str, shape))}), or '*' for all")
    return tuple(index)


def _assemble(name: str, shape: tuple[int, ...], items: list[tuple[Index, Any]],
              batch: tuple[int, ...]) -> Any:
    array = np.zeros(batch + shape)
    given = np.zeros(shape, dtype=bool)
    for index, value in sorted(items, key=lambda item: -item[0].count(None)):
        where = tuple(slice(None) if i is None else i for i in index)
        v = np.asarray(value, dtype=float)
        array[(slice(None),) * len(batch) + where] = v.reshape(v.shape + (1,) * index.count(None))
        given[where] = True
    if not given.all():
        missing = [f"{name}[{','.join(map(str, i))}]" for i in np.argwhere(~given)]
        shown = ", ".join(f"'{m}'" for m in missing[:3]) + (", ..." if len(missing) > 3 else "")
        raise InputError("FR501", f"missing input element{'s' if len(missing) > 1 else ''} "
                         f"{shown} ({len(missing)} of {given.size}); '{name}[*]=V' sets "
                         "every element")
    return array
