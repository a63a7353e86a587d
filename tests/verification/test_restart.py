"""Checkpoint/restart and crash safety: a restarted run reproduces the continuous run bit for bit;
a run killed with SIGKILL at random moments leaves every reported snapshot readable and restarts
from its last checkpoint to the same result; SIGTERM stops with a checkpoint."""

import os
import random
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import detsph
from detsph import RunInterrupted

FIELDS = ("x", "v", "rho", "p", "e", "W", "h", "id", "material", "t_light", "p_front", "t_shock")

#: programmed burn (problem 1), reactive MK-R kinetics (problem 2 with its front memory and
#: the kinetics stage's burn-rate limiter, which the checkpoint must carry), and I&G with the
#: smoothed kinetics density (both problem-2 cases with the deck's corrected gradient)
RESTART_CASES = {
    "p1": ("p1", ["resolution.n=200",
                  "output.times=['0.5 us', '1 us', '1.5 us', '2 us', '2.5 us']"]),
    "p2-mk": ("p2", ["resolution.n=200", "materials.he.from='tatb-mk'", "time.end='2 us'",
                     "output.times=['0.5 us', '1 us', '1.5 us']"]),
    # I&G with the rate law on the kernel estimate of the reactant density (recomputed from
    # the state each step, so nothing more to carry)
    "p2-ig-smoothed": ("p2", ["resolution.n=200", "sph.kinetics_density='smoothed'",
                              "time.end='1.5 us'", "output.times=['0.5 us', '1 us']"]),
}


def _same_runs(a, b):
    ra, rb = detsph.read_run(a), detsph.read_run(b)
    assert list(ra.times) == list(rb.times)
    for sa, sb in zip(ra, rb, strict=True):
        assert sa.step == sb.step
        for f in FIELDS:
            assert np.array_equal(sa[f], sb[f]), (sa.t, f)


@pytest.mark.parametrize("case", RESTART_CASES)
def test_restart_is_bit_for_bit(tmp_path, case):
    deck, sets = RESTART_CASES[case]
    full = detsph.Simulation(detsph.load_deck(deck, sets))
    full.run(tmp_path / "full", progress=False)
    assert full.step_count > 157
    sim = detsph.Simulation(detsph.load_deck(deck, sets))
    advance = sim.advance

    def stop_after(t_target, _calls=[0]):  # noqa: B006 - a counter on purpose
        _calls[0] += 1
        if _calls[0] == 157:  # between output times, mid-run
            sim._stop = signal.SIGTERM
        return advance(t_target)

    sim.advance = stop_after
    with pytest.raises(RunInterrupted):
        sim.run(tmp_path / "split", progress=False)
    assert detsph.read_run(tmp_path / "split").manifest["status"].startswith("interrupted")
    res = detsph.Simulation(detsph.load_deck(deck, sets)).run(tmp_path / "split",
                                                              progress=False, restart=True)
    assert res.manifest["restarted_from_step"] == 157
    _same_runs(tmp_path / "full", tmp_path / "split")
    man_full = detsph.read_run(tmp_path / "full").manifest
    for key in ("steps", "energy_error", "limiter_counts", "neighbour_rebuilds", "eos_fallbacks",
                "chemical_energy_released"):
        assert res.manifest[key] == man_full[key], key


KILL_N = int(os.environ.get("DETSPH_KILL_N", "600"))


def _cli_run(out, *extra, n=600):
    return [sys.executable, "-m", "detsph", "run", "p1", "--out", str(out), "--quiet",
            "--set", f"resolution.n={n}", "--set", "output.every='0.25 us'",
            "--checkpoint-every", "0", *extra]


KILLS = int(os.environ.get("DETSPH_KILLS", "3"))


def test_sigkill_at_random_moments(tmp_path):
    """Kill a real run KILLS times (3; set DETSPH_KILLS for more) at random moments; after each
    kill every snapshot on disk reads and the restart continues; the final result equals an
    uninterrupted run bit for bit."""
    _kill_campaign(tmp_path, KILLS, seed=2026)


@pytest.mark.slow
def test_sigkill_campaign(tmp_path):
    """The long campaign (opt in with -m slow): 20 kills at random moments."""
    _kill_campaign(tmp_path, 20, seed=7)


def _kill_campaign(tmp_path, n_kills, seed):
    ref = tmp_path / "ref"
    subprocess.run(_cli_run(ref, n=KILL_N), check=True, capture_output=True, timeout=900)
    out = tmp_path / "killed"
    rng = random.Random(seed)
    kills = 0
    restart = False
    while True:
        proc = subprocess.Popen(_cli_run(out, *(["--restart"] if restart else []), n=KILL_N),
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        if kills < n_kills:
            # wait for the run to be stepping (imports and compilation done), then kill
            deadline = time.monotonic() + 300
            marker = out / "checkpoint.h5"
            mtime = marker.stat().st_mtime_ns if marker.exists() else 0
            while proc.poll() is None and time.monotonic() < deadline and not (
                    marker.exists() and marker.stat().st_mtime_ns != mtime):
                time.sleep(0.02)
            time.sleep(rng.uniform(0.0, 0.6))
        if proc.poll() is None and kills < n_kills:
            proc.send_signal(signal.SIGKILL)
            proc.wait()
            kills += 1
            run = detsph.read_run(out)  # every snapshot reported so far must read
            assert len(run) >= 1
            for s in run:
                assert s.rho.shape == (4 * KILL_N,) and np.all(np.isfinite(s.rho))
            restart = True
            continue
        _, err = proc.communicate(timeout=600)
        assert proc.returncode == 0, err.decode()
        break
    assert kills == n_kills
    _same_runs(ref, out)


@pytest.mark.skipif(os.name != "posix", reason="signals")
def test_sigterm_writes_checkpoint_and_exits_nonzero(tmp_path):
    out = tmp_path / "term"
    proc = subprocess.Popen(_cli_run(out), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    first = out / "snapshots" / "snap_00000.h5"  # written just before the time loop starts
    deadline = time.monotonic() + 300
    while proc.poll() is None and not first.exists() and time.monotonic() < deadline:
        time.sleep(0.02)
    time.sleep(0.5)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    if proc.returncode == 0:
        pytest.skip("the run finished before the signal")
    assert proc.returncode == 128 + signal.SIGTERM
    assert b"continue with --restart" in err and b"Traceback" not in err
    assert (out / "checkpoint.h5").is_file()
    man = detsph.read_run(out).manifest
    assert man["status"].startswith("interrupted")
