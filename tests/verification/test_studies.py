"""The studies end to end at low resolution, against the trends their references define; run in
parallel (``workflows.executor``: processes, a Dask cluster) they give the serial tables and
reuse their finished variants."""

import csv
import json
import os

import pytest

from detsph.errors import DeckError, VariantError
from detsph.workflows.executor import Executor, Task, threads_per_task
from detsph.workflows.p1 import study_p1
from detsph.workflows.p2 import study_p2
from detsph.workflows.problems2d import study_2d, variant_task


def test_study_p2_pipeline_and_pop_plot_trend(tmp_path):
    """`detsph study p2` at low resolution: the table has the issue's columns, the run distance
    falls as the input pressure rises (the Pop plot's defining trend), the impedance-matched
    input pressure rises with the screen velocity, and the figure is written."""
    rows = study_p2(tmp_path, ["resolution.n=300", "velocities=[0.85, 1.15]",
                               "kinetics=['ig-lx17-1997']"], progress=False)
    with (tmp_path / "pop_plot.csv").open() as f:
        table = list(csv.DictReader(f))
    assert {"kinetics", "U_kms", "P_GPa", "xstar_mm", "tstar_us"} <= set(table[0])
    assert [r["kinetics"] for r in table] == ["ig-lx17-1997"] * 2
    assert rows[1]["P_GPa"] > rows[0]["P_GPa"] > 7.0
    assert 0 < rows[1]["xstar_mm"] < rows[0]["xstar_mm"] < 45.0
    assert rows[1]["tstar_us"] < rows[0]["tstar_us"]
    assert (tmp_path / "pop_plot.png").stat().st_size > 10_000


# ----------------------------------------------------------------------------- parallel studies
P5_COARSE = ["resolution.dx='0.05 cm'", "time.end='1 us'", "output.every='0.25 us'"]
P1_COARSE = ["time.end='1 us'", "output.times=['0.5 us', '1 us']"]
WALL_CLOCK = ("wall_s",)


def _table(path):
    """A study's CSV as rows of strings, the wall-clock columns left out."""
    with open(path) as f:
        return [{k: v for k, v in r.items() if k not in WALL_CLOCK} for r in csv.DictReader(f)]


def _manifest(d):
    return json.loads((d / "manifest.json").read_text())


@pytest.fixture(scope="module")
def p5_serial(tmp_path_factory):
    """Problem 5, both variants, coarse, one after another in this process."""
    out = tmp_path_factory.mktemp("p5_serial")
    study_2d("p5", out, P5_COARSE, progress=False)
    return out


@pytest.fixture(scope="module")
def p5_jobs2(tmp_path_factory):
    out = tmp_path_factory.mktemp("p5_jobs2")
    study_2d("p5", out, P5_COARSE, progress=False, executor=Executor(jobs=2))
    return out


def test_jobs2_study_matches_the_serial_one(p5_serial, p5_jobs2):
    """`--jobs 2` gives the serial study's outcomes and front histories: every column but the
    wall-clock time, exactly (measured: the kernels give the same bits at 1 and 2 Numba
    threads, energy error included), in variant order; each variant ran in a worker with
    cores // 2 threads."""
    serial, par = _table(p5_serial / "outcomes.csv"), _table(p5_jobs2 / "outcomes.csv")
    assert [r["variant"] for r in par] == ["delta=0.2", "delta=0.4"]
    assert par == serial
    assert (p5_jobs2 / "history.csv").read_text() == (p5_serial / "history.csv").read_text()
    for v in ("delta_0.2", "delta_0.4"):
        assert _manifest(p5_jobs2 / v)["numba_threads"] == threads_per_task(2)
        assert (p5_jobs2 / f"{v}_W_t1.png").is_file()
    assert (p5_jobs2 / "history.png").is_file()


def test_parallel_rerun_reuses_finished_variants_and_reruns_the_killed_one(p5_serial, p5_jobs2):
    """A study killed during one variant (its manifest left 'interrupted') and run again with
    `--jobs 2` reruns that variant only, and gives the same table."""
    kept, killed = p5_jobs2 / "delta_0.2", p5_jobs2 / "delta_0.4"
    before = {d: ((d / "manifest.json").stat().st_mtime_ns, _manifest(d)) for d in (kept, killed)}
    man = before[killed][1] | {"status": "interrupted: stopped by signal SIGTERM"}
    (killed / "manifest.json").write_text(json.dumps(man))
    mark = (killed / "manifest.json").stat().st_mtime_ns
    study_2d("p5", p5_jobs2, P5_COARSE, progress=False, executor=Executor(jobs=2))
    assert (kept / "manifest.json").stat().st_mtime_ns == before[kept][0]  # reused
    assert _manifest(kept) == before[kept][1]
    assert (killed / "manifest.json").stat().st_mtime_ns > mark  # ran again
    again = _manifest(killed)
    assert again["status"] == "finished" and again["wall_s"] != before[killed][1]["wall_s"]
    assert _table(p5_jobs2 / "outcomes.csv") == _table(p5_serial / "outcomes.csv")


def test_p1_jobs2_table_matches_the_serial_one(tmp_path):
    """The problem-1 error table (two resolutions) is the same with `--jobs 2`."""
    study_p1(tmp_path / "serial", P1_COARSE, resolutions=(100, 200), progress=False)
    study_p1(tmp_path / "jobs2", P1_COARSE, resolutions=(100, 200), progress=False,
             executor=Executor(jobs=2))
    serial, par = _table(tmp_path / "serial" / "p1_errors.csv"), \
        _table(tmp_path / "jobs2" / "p1_errors.csv")
    assert [r["n"] for r in par] == ["100", "100", "200", "200"] and par == serial
    assert (tmp_path / "jobs2" / "p1_convergence.png").is_file()


def test_study_on_a_dask_cluster_matches_the_serial_one(p5_serial, tmp_path):
    """`--scheduler ADDRESS`: the variants run on a two-worker local Dask cluster (separate
    processes sharing this filesystem) and the outcomes are the serial study's."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        lines = []
        study_2d("p5", tmp_path, P5_COARSE, progress=False,
                 executor=Executor(scheduler=cluster.scheduler_address, log=lines.append))
        assert _table(tmp_path / "outcomes.csv") == _table(p5_serial / "outcomes.csv")
        assert (tmp_path / "history.csv").read_text() == \
            (p5_serial / "history.csv").read_text()
        threads = {_manifest(tmp_path / v)["numba_threads"] for v in ("delta_0.2", "delta_0.4")}
        assert threads == {max(1, (os.cpu_count() or 1) // 2)}  # host cores over its 2 workers
        assert sum(" finished in " in ln for ln in lines) == 2
        # a variant failing on a worker comes back named, with the deck error as its cause
        bad = Task("bad deck", variant_task, ("p5", "delta=0.2", [*P5_COARSE, "sph.alpha=one"],
                                              str(tmp_path / "bad"), False))
        good = Task("good", variant_task, ("p5", "delta=0.2", P5_COARSE,
                                           str(tmp_path / "delta_0.2"), False))
        with pytest.raises(VariantError, match="variant 'bad deck' failed: DeckError") as e:
            Executor(scheduler=cluster.scheduler_address).run([bad, good])
        assert isinstance(e.value.cause, DeckError)
