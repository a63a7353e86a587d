"""Bad input never ends in a traceback from deep inside, and an instability is reported with
the step, time, particle, material and position, plus a diagnostic snapshot."""

import copy
import tomllib

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import detsph
from detsph.deck import PROBLEMS_DIRS, problem_from_dict
from detsph.errors import DeckError, InstabilityError
from detsph.geometry import build_particles
from detsph.io import read_snapshot

DECKS = sorted(p for d in PROBLEMS_DIRS if d.is_dir() for p in d.glob("*.toml"))


def _paths(d, prefix=()):
    """Every key path of a nested deck (tables, lists, leaves)."""
    if isinstance(d, dict):
        for k, v in d.items():
            yield (*prefix, k)
            yield from _paths(v, (*prefix, k))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            yield (*prefix, i)
            yield from _paths(v, (*prefix, i))


VALUES = st.one_of(st.none(), st.booleans(), st.integers(-10, 10 ** 6),
                   st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
                   st.sampled_from(["3 us", "-1 cm", "0 mm", "1 g/cm3", "2 GPa", "wall",
                                    "periodic", "he", "abc km/s", "1e400 mm"]),
                   st.lists(st.sampled_from(["1 cm", "0 cm", 1.0, "x"]), max_size=3),
                   st.dictionaries(st.sampled_from(["type", "from", "a"]), st.just("z"),
                                   max_size=2))


@pytest.mark.parametrize("deck_path", DECKS, ids=lambda p: p.stem)
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_random_mutations_load_or_raise_deck_error(deck_path, data):
    base = tomllib.loads(deck_path.read_text())
    deck = copy.deepcopy(base)
    paths = list(_paths(deck))
    for _ in range(data.draw(st.integers(1, 3))):
        path = data.draw(st.sampled_from(paths))
        node = deck
        try:
            for k in path[:-1]:
                node = node[k]
            action = data.draw(st.sampled_from(["set", "delete", "add"]))
            if action == "delete":
                del node[path[-1]]
            elif action == "set":
                node[path[-1]] = data.draw(VALUES)
            elif isinstance(node, dict):
                node[data.draw(st.text(min_size=1, max_size=6))] = data.draw(VALUES)
        except (KeyError, IndexError, TypeError):
            continue
    try:
        prob = problem_from_dict(deck, source=str(deck_path))
        if prob.domain.lengths[0] / prob.domain.dx < 2e4:  # keep the build cheap
            build_particles(prob)
    except DeckError:
        pass


def test_instability_report_and_diagnostic(tmp_path):
    prob = detsph.load_deck("p1", ["resolution.n=100"])
    parts = build_particles(prob)
    parts.e[150] = np.nan  # a corrupted particle
    sim = detsph.Simulation(prob, particles=parts)
    with pytest.raises(InstabilityError) as exc:
        sim.run(tmp_path, progress=False)
    msg = str(exc.value)
    assert "step 1," in msg and "particle id" in msg and "material 'he'" in msg
    assert "x = (" in msg and "non-finite" in msg
    diag = read_snapshot(tmp_path / "diagnostic.h5")
    # the corrupted particle, the neighbours it infected within the step, and theirs
    assert 150 in diag.id.tolist() and 4 < diag.n < 100
    assert np.isnan(diag.e).any() and np.isfinite(diag.e).any()
    man = detsph.read_run(tmp_path).manifest
    assert man["status"].startswith("unstable") and man["diagnostic"].endswith("diagnostic.h5")


def test_empty_region_is_a_deck_error():
    with pytest.raises(DeckError, match=r"\[regions.0\] region 'explosive' holds no particle"):
        detsph.load_deck("p1", ["regions.0.y=['0 cm', '0.001 mm']"])
