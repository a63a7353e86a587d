"""A run folder reproduces its run: the resolved deck writes every material in full (mixture
phases and burn model included) and loads back to the same problem; a study reuses a finished
run only while the resolved parameters and the detsph version are unchanged."""

import shutil
import tomllib

import pytest

from detsph import Simulation, load_deck, materials
from detsph.deck import problem_from_dict
from detsph.workflows import p2, reuse

TINY = ["resolution.n=150", "velocities=[1.0]", "kinetics=['mk']", "time.end='0.4 us'",
        "output.every='0.2 us'"]
P1_TINY = ["resolution.n=60", "time.end='0.2 us'", "output.times=[]"]


def test_resolved_deck_writes_mixture_phases_in_full(tmp_path):
    prob = load_deck("p2", ["materials.he.from='tatb-mk'", "resolution.n=60",
                            "time.end='0.1 us'"])
    Simulation(prob).run(tmp_path, progress=False)
    deck = tomllib.loads((tmp_path / "deck.toml").read_text())
    he = deck["materials"]["he"]
    assert "from" not in he and he["burn"]["model"] == "mk"
    assert he["eos"]["reactant"]["eos"]["type"] == "jwl"  # the phase itself, not its name
    assert he["eos"]["products"]["eos"]["A"]
    again = problem_from_dict(deck)  # the run folder alone rebuilds the problem
    assert again.materials["he"].reactant.params == prob.materials["he"].reactant.params
    assert again.materials["he"].burn == prob.materials["he"].burn


def _count_runs(monkeypatch):
    calls = []
    real = Simulation.run

    def counted(self, *a, **k):
        calls.append(1)
        return real(self, *a, **k)

    monkeypatch.setattr(Simulation, "run", counted)
    return calls


def test_study_reruns_when_a_material_file_changes(tmp_path, monkeypatch):
    lib = tmp_path / "lib"
    lib.mkdir()
    monkeypatch.setenv("DETSPH_MATERIALS", str(lib))
    calls = _count_runs(monkeypatch)
    out = tmp_path / "study"
    p2.study_p2(out, TINY, progress=False)
    assert len(calls) == 1
    p2.study_p2(out, TINY, progress=False)  # nothing changed: the run is reused
    assert len(calls) == 1
    # a user's copy of a mixture phase, one constant edited, now shadows the shipped set
    src = materials.HERE / "lx17-reactant.toml"
    text = src.read_text().replace('Cv = "1.306 J/(g*K)"', 'Cv = "1.31 J/(g*K)"')
    assert text != src.read_text()
    (lib / "lx17-reactant.toml").write_text(text)
    assert materials.get("lx17-reactant").params["Cv"] == pytest.approx(1.31e-3)
    p2.study_p2(out, TINY, progress=False)
    assert len(calls) == 2


def test_reuse_needs_the_same_version_and_source(tmp_path, monkeypatch):
    prob = load_deck("p1", P1_TINY)
    Simulation(prob).run(tmp_path, progress=False)
    assert reuse.finished_run(tmp_path, prob) is not None
    with monkeypatch.context() as m:
        m.setattr(reuse, "__version__", "0.0.0-other")
        assert reuse.finished_run(tmp_path, prob) is None
    monkeypatch.setattr(reuse, "source_digest", lambda: "edited-source")
    assert reuse.finished_run(tmp_path, prob) is None


def test_reuse_refuses_an_unfinished_or_other_run(tmp_path):
    prob = load_deck("p1", P1_TINY)
    assert reuse.finished_run(tmp_path / "none", prob) is None
    Simulation(prob).run(tmp_path / "a", progress=False)
    other = load_deck("p1", [*P1_TINY, "sph.alpha=1.5"])
    assert reuse.finished_run(tmp_path / "a", other) is None
    shutil.copytree(tmp_path / "a", tmp_path / "b")
    (tmp_path / "b" / "deck.toml").write_text("not toml [")
    assert reuse.finished_run(tmp_path / "b", prob) is None
