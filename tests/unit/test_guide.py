"""docs/guide.md cannot drift from its deck: every key problems/gap_test.toml uses is
documented in the guide (as `section.key`, list tables as `regions.key`, named material tables
as `materials.NAME.key`), and every material set the deck names is one the library ships."""

import re
import tomllib
from pathlib import Path

from detsph import materials

ROOT = Path(__file__).resolve().parents[2]
DECK = ROOT / "problems" / "gap_test.toml"
GUIDE = ROOT / "docs" / "guide.md"


def deck_keys(node, prefix: str = "") -> set[str]:
    """Dotted paths of every leaf key of a deck: list items drop their index, the named
    tables under [materials] become NAME."""
    out = set()
    if isinstance(node, list) and node and all(isinstance(x, dict) for x in node):
        for item in node:
            out |= deck_keys(item, prefix)
        return out
    if not isinstance(node, dict):
        return {prefix}
    for k, v in node.items():
        key = "NAME" if prefix == "materials" else k
        out |= deck_keys(v, f"{prefix}.{key}" if prefix else key)
    return out


def test_every_deck_key_is_documented_in_the_guide():
    keys = deck_keys(tomllib.loads(DECK.read_text()))
    assert {"time.end", "resolution.dx", "sph.h_factor", "regions.x", "detonators.type",
            "materials.NAME.from", "boundary.bottom", "output.every"} <= keys
    documented = set(re.findall(r"`([a-z_]+(?:\.[A-Za-z_]+)+)`", GUIDE.read_text()))
    missing = sorted(keys - documented)
    assert not missing, f"keys of gap_test.toml not documented in docs/guide.md: {missing}"


def test_deck_materials_are_shipped_sets():
    deck = tomllib.loads(DECK.read_text())
    used = {m["from"] for m in deck["materials"].values()}
    assert used <= set(materials.names()), used - set(materials.names())
    assert "sample" in deck["materials"]  # the study measures the material named "sample"
