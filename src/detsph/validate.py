"""The one validation dialect of detsph's TOML input, shared by decks and material files.

A :class:`Where` knows the file and its text, so every error is a :class:`DeckError` of the
form ``FILE:LINE: [key.path] what is wrong (what was expected)``.  The readers take a table,
a key and the key path of the table, check type, unit and range, and return the value in
internal units (``detsph.units``) or the default they are given.
"""

from __future__ import annotations

import difflib
import math
from typing import Any

from .errors import DeckError
from .units import UnitError, parse_quantity

REQUIRED = object()


def is_index(part: str) -> bool:
    """A list index in a key path ('²'.isdigit() is true, but int('²') fails)."""
    return part.isascii() and part.isdigit()


def did_you_mean(word: object, choices) -> str:
    close = difflib.get_close_matches(str(word), [str(c) for c in choices], n=1)
    return f"; did you mean '{close[0]}'?" if close else ""


class Where:
    """Where we are in an input file: its name and text (for line numbers)."""

    def __init__(self, source: str, text: str = ""):
        self.source, self.lines = source, text.splitlines()

    def line_of(self, path: list[str]) -> int | None:
        """Line number of the key ``path[-1]`` inside the table ``path[:-1]`` (best effort)."""
        names = [p for p in path if not is_index(p)]
        if not names:
            return None
        if len(path) >= 2 and is_index(path[1]):  # the k-th [[table]] of an array of tables
            hits = [n for n, line in enumerate(self.lines, 1)
                    if line.strip().replace(" ", "") == f"[[{path[0]}]]"]
            k = int(path[1])
            if k < len(hits):
                if len(path) == 2:
                    return hits[k]
                for n in range(hits[k] + 1, len(self.lines) + 1):
                    s = self.lines[n - 1].strip()
                    if s.startswith("["):
                        break
                    if s.split("=")[0].strip() == path[2]:
                        return n
                return hits[k]
        key, tables = names[-1], names[:-1]
        current: list[str] = []
        for n, line in enumerate(self.lines, 1):
            s = line.strip()
            if s.startswith("["):
                current = s.strip("[]").strip().split(".")
                if current == names:
                    return n
                continue
            if s.split("=")[0].strip() == key and current[-len(tables):] == tables[-len(current):]:
                if not tables or current == tables:
                    return n
        return None

    def error(self, path: list[str], msg: str) -> DeckError:
        line = self.line_of(path)
        where = f"{self.source}:{line}" if line else self.source
        return DeckError(f"{where}: [{'.'.join(path)}] {msg}")


def check_keys(ctx: Where, table: Any, allowed, path: list[str]) -> None:
    """``table`` is a table whose keys are all in ``allowed``."""
    if not isinstance(table, dict):
        raise ctx.error(path, f"expected a table, got {table!r}")
    for k in table:
        if k not in allowed:
            raise ctx.error(path + [k], f"unknown key '{k}'{did_you_mean(k, allowed)} "
                            f"(allowed: {', '.join(allowed)})")


def number(ctx: Where, table: dict, key: str, path: list[str], default=REQUIRED, *,
           positive=False, integer=False):
    """A plain number (no unit)."""
    if key not in table:
        if default is REQUIRED:
            raise ctx.error(path + [key], "missing (a number)")
        return default
    v = table[key]
    ok = isinstance(v, int) if integer else isinstance(v, int | float)
    if isinstance(v, bool) or not ok or not math.isfinite(v):
        kind = "an integer" if integer else "a number"
        raise ctx.error(path + [key], f"= {v!r}: expected {kind}")
    if positive and not v > 0:
        raise ctx.error(path + [key], f"= {v!r}: must be positive")
    return v


def quantity(ctx: Where, table: dict, key: str, dim: str, path: list[str], default=REQUIRED, *,
             positive=False):
    """A number with a unit of dimension ``dim``, in internal units."""
    if key not in table:
        if default is REQUIRED:
            raise ctx.error(path + [key], f"missing (a {dim} with a unit)")
        return default
    try:
        v = parse_quantity(table[key], dim)
    except UnitError as exc:
        raise ctx.error(path + [key], str(exc)) from None
    if positive and not v > 0:
        raise ctx.error(path + [key], f"= {table[key]!r}: must be positive")
    return v


def value(ctx: Where, table: dict, key: str, dim: str | None, path: list[str]):
    """A quantity of dimension ``dim``, or a plain number where ``dim`` is None."""
    return float(number(ctx, table, key, path)) if dim is None else \
        quantity(ctx, table, key, dim, path)


def pair(ctx: Where, table: dict, key: str, dim: str | None, path: list[str], default=REQUIRED):
    """Two numbers (dim None) or two quantities of dimension ``dim``."""
    if key not in table:
        if default is REQUIRED:
            raise ctx.error(path + [key], f"missing (two {dim} values with units)")
        return default
    v = table[key]
    if not isinstance(v, list) or len(v) != 2:
        raise ctx.error(path + [key], f"= {v!r}: expected a list of two {dim} values")
    out = []
    for j, item in enumerate(v):
        if dim is None:
            if isinstance(item, bool) or not isinstance(item, int | float):
                raise ctx.error(path + [key], f"= {v!r}: item {j} must be a number")
            out.append(float(item))
        else:
            try:
                out.append(parse_quantity(item, dim))
            except UnitError as exc:
                raise ctx.error(path + [key], f"item {j}: {exc}") from None
    return tuple(out)


def interval(ctx: Where, table: dict, key: str, path: list[str], default=REQUIRED):
    """[min, max] lengths with min < max."""
    v = pair(ctx, table, key, "length", path, default)
    if v is not None and not v[1] > v[0]:
        raise ctx.error(path + [key], f"= {table[key]!r}: need min < max")
    return v


def choice(ctx: Where, table: dict, key: str, choices, path: list[str], default=REQUIRED):
    """One of ``choices``."""
    if key not in table:
        if default is REQUIRED:
            raise ctx.error(path + [key], f"missing (one of {', '.join(choices)})")
        return default
    v = table[key]
    if v not in choices:
        raise ctx.error(path + [key], f"= {v!r}: expected one of {', '.join(choices)}"
                        f"{did_you_mean(v, choices)}")
    return v


def deep_merge(base: dict, over: dict) -> dict:
    """``base`` with ``over`` laid on top, tables merged key by key (a deck may change one EOS
    constant of a shipped material, or of one phase of a reacting explosive)."""
    out = dict(base)
    for k, v in over.items():
        out[k] = deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k),
                                                                              dict) else v
    return out


def flag(ctx: Where, table: dict, key: str, path: list[str], default: bool) -> bool:
    """true or false."""
    v = table.get(key, default)
    if not isinstance(v, bool):
        raise ctx.error(path + [key], f"= {v!r}: expected true or false")
    return v
