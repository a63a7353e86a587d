"""The one Numba cache policy (``detsph.jit``): caching is on, in a folder keyed by the source
of every kernel file, so an edit to a callee in another file can never run stale code."""

import os
import subprocess
import sys

import pytest

from detsph import jit


@pytest.mark.skipif(os.environ.get("DETSPH_NUMBA_CACHE") == "0", reason="cache switched off")
def test_cache_is_on_and_keyed_by_the_source():
    assert jit.CACHE and jit.CACHE_DIR is not None
    assert jit.CACHE_DIR.name == f"numba-{jit.source_digest()}"


def test_digest_changes_with_any_kernel_file(tmp_path, monkeypatch):
    pkg = tmp_path / "pkg"
    (pkg / "eos").mkdir(parents=True)
    (pkg / "eos" / "a.py").write_text("from ..jit import njit\n@njit\ndef f(x):\n    return x\n")
    (pkg / "b.py").write_text("x = 1\n")
    monkeypatch.setattr(jit, "PACKAGE", pkg)
    d0 = jit.source_digest()
    (pkg / "b.py").write_text("x = 2\n")  # no compiled function there: same cache
    assert jit.source_digest() == d0
    (pkg / "eos" / "a.py").write_text("from ..jit import njit\n@njit\ndef f(x):\n    return 2*x\n")
    assert jit.source_digest() != d0


def test_switch_off_compiles_in_memory():
    code = "import detsph.jit as j; print(j.CACHE, j.CACHE_DIR)"
    env = {**os.environ, "DETSPH_NUMBA_CACHE": "0"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False", "None"]
