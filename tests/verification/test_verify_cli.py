"""`detsph verify --quick`: the whole suite runs within CI and every check passes against its
independent reference (exact Riemann, Noh and Sedov solutions, CJ + Taylor wave, the paper's
Al Hugoniot, CJ states, the grid code, RZ Noh and the spherical Taylor wave)."""

import csv

from detsph.cli import main


def test_verify_quick_passes_and_writes_its_report(tmp_path, capsys):
    """In the test process, so the runs the other verification tests made (the same problems
    at the same resolutions, ``workflows.verify.once``) are not computed again."""
    out = tmp_path / "verify"
    rc = main(["verify", "--quick", "--out", str(out)])
    printed = capsys.readouterr()
    assert rc == 0, printed.out[-3000:] + printed.err[-3000:]
    with (out / "checks.csv").open() as f:
        checks = list(csv.DictReader(f))
    groups = {c["group"] for c in checks}
    for g in ("Sod (SPH)", "Sod (grid)", "Noh 2D (SPH)", "Sedov 2D (SPH)", "P1 wall (SPH)",
              "P1 wall (grid)", "EOS", "P2 SPH vs grid (I&G LX-17)", "Noh RZ spherical (SPH)",
              "Noh RZ cylindrical (SPH)", "Point detonation RZ (SPH)", "Sod (grid2d)",
              "Noh planar (grid2d)", "Wall reflection (grid2d)", "Sedov 2D (grid2d)",
              "P1 wall (grid2d)"):
        assert g in groups, g
    failed = [c for c in checks if c["pass"] != "True"]
    assert not failed, failed
    assert all(c["reference"] and c["source"] for c in checks)
    # every check has a bound it can fail; figures without one are measurements, apart
    assert all(any(op in c["bound"] for op in ("<", ">", "within", "completes"))
               for c in checks), [c["bound"] for c in checks]
    assert (out / "measurements.csv").is_file()
    report = (out / "report.md").read_text()
    assert f"{len(checks)} of {len(checks)} checks pass" in report
    assert (out / "sod.png").is_file() and (out / "p1.png").is_file()
    # the problem-2 runs are kept with the code that made them, for a verify started again
    kept = sorted((out / "p2_runs").glob("*.json"))
    assert [k.name for k in kept] == ["lx17-ig1997_grid_U1_n600.json",
                                      "lx17-ig1997_sph_U1_n600.json"]


def test_p2_runs_are_reused_only_from_the_same_code(tmp_path, monkeypatch):
    """``p2_run`` keeps each problem-2 run as JSON stamped with the version and source that
    computed it: the same code reads it back without running, another code runs it again."""
    import json

    from detsph.workflows import verify as V

    calls = []

    def fake(U, n, material, code):
        calls.append((U, n, material, code))
        return {"xstar": 4.0 + len(calls), "tstar": 1.0, "energy": 0.0}

    monkeypatch.setattr(V, "p2_xstar", fake)
    first = V.p2_run(tmp_path, 1.0, 300, "lx17-ig1997", "grid")
    assert first["xstar"] == 5.0 and len(calls) == 1
    assert V.p2_run(tmp_path, 1.0, 300, "lx17-ig1997", "grid") == first and len(calls) == 1
    path = tmp_path / "lx17-ig1997_grid_U1_n300.json"
    rec = json.loads(path.read_text())
    rec["detsph_source"] = "another source"
    path.write_text(json.dumps(rec))
    assert V.p2_run(tmp_path, 1.0, 300, "lx17-ig1997", "grid")["xstar"] == 6.0
    assert len(calls) == 2 and json.loads(path.read_text())["detsph_source"] != "another source"
    path.write_text("{truncated")  # a damaged record is run again, not an error
    assert V.p2_run(tmp_path, 1.0, 300, "lx17-ig1997", "grid")["xstar"] == 7.0

    def unstable(U, n, material, code):
        raise V.InstabilityError("particle 7 left the domain")

    monkeypatch.setattr(V, "p2_xstar", unstable)
    assert V.p2_run(tmp_path, 1.35, 300, "tatb-mk", "sph") == {
        "unstable": "particle 7 left the domain"}


def test_p2_runs_in_two_processes_equal_the_serial_runs(tmp_path):
    """``verify --jobs 2``: the problem-2 runs of a level, the longest first (finest n, SPH,
    slowest screen), computed in two spawned processes, give the serial runs' x* to the bit."""
    from detsph.workflows.executor import Executor
    from detsph.workflows.verify import p2_tasks, p2_xstar

    lv = {"p2": (1.0, 1.35), "p2_ns": (300, 600),
          "p2_kinetics": (("I&G", "lx17-ig1997"), ("MK-R", "tatb-mk"))}
    tasks = p2_tasks(tmp_path, lv)
    assert len(tasks) == 16
    assert [t.args[1:] for t in tasks[:5]] == [
        (1.0, 600, "lx17-ig1997", "sph"), (1.0, 600, "tatb-mk", "sph"),
        (1.35, 600, "lx17-ig1997", "sph"), (1.35, 600, "tatb-mk", "sph"),
        (1.0, 600, "lx17-ig1997", "grid")]
    assert {t.args[1:] for t in tasks} == {(U, n, m, c) for U in (1.0, 1.35) for n in (300, 600)
                                           for m in ("lx17-ig1997", "tatb-mk")
                                           for c in ("sph", "grid")}
    grid = [t for t in tasks if t.args[4] == "grid" and t.args[3] == "lx17-ig1997"]
    got = Executor(jobs=2).run(grid)
    for t, r in zip(grid, got, strict=True):
        U, n, material, code = t.args[1:]
        assert r["xstar"] == p2_xstar(U, n, material=material, code=code)["xstar"]
    assert len(list(tmp_path.glob("*.json"))) == len(grid)
