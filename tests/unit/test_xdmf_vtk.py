"""snapshots.xdmf read by VTK's XDMF readers, the code ParaView runs when it opens the file.

``vtkXdmf3Reader`` (ParaView's default "Xdmf3 Reader") is in ParaView's and conda-forge's VTK
but not in the ``vtk`` wheel on PyPI (XDMF 3 needs Boost); ``vtkXdmfReader`` (ParaView's
"XDMF Reader", module vtkIOXdmf2) is in the wheel.  Each reader found is checked: the time
steps are the snapshot times, and at two of them the points and every field are the HDF5
values.
"""

from __future__ import annotations

import importlib
from pathlib import Path

import h5py
import numpy as np
import pytest

from detsph import io

vtk = pytest.importorskip("vtk")
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonExecutionModel import (  # noqa: E402
    vtkStreamingDemandDrivenPipeline as SDDP,
)

MATERIALS = ["PBX-9502", "copper"]
TIMES = [0.0, 0.5, 1.25, 3.0]
N = 13


def _reader(module: str, name: str):
    try:
        return getattr(importlib.import_module(f"vtkmodules.{module}"), name)
    except (ImportError, AttributeError):
        pytest.skip(f"this VTK has no {module}.{name}")


def _fields(n: int, seed: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {
        "x": rng.normal(size=(n, 2)), "v": rng.normal(size=(n, 2)),
        "rho": rng.uniform(1.0, 9.0, n), "p": rng.uniform(0.0, 30.0, n),
        "e": rng.uniform(0.0, 5.0, n), "W": rng.uniform(0.0, 1.0, n),
        "mass": rng.uniform(0.1, 1.0, n), "h": rng.uniform(0.05, 0.2, n),
        "material": rng.integers(0, 2, n), "id": rng.permutation(n).astype(np.int64) + 10**10,
        "c": rng.uniform(1.0, 5.0, n), "t_light": np.where(rng.random(n) < 0.3, np.inf,
                                                           rng.uniform(0.0, 2.0, n)),
        "acc": rng.normal(size=(n, 2)),  # an extra (N, 2) field
    }


def _write_run(d: Path) -> None:
    """Four snapshots, the last two after a restart (the index rebuilt by ``resume``)."""
    w = io.SnapshotWriter(d, MATERIALS)
    for k, t in enumerate(TIMES[:2]):
        w.write(t, 7 * k, _fields(N, k))
    w = io.SnapshotWriter.resume(d, MATERIALS, 2)
    for k, t in enumerate(TIMES[2:], start=2):
        w.write(t, 7 * k, _fields(N, k))


def _leaf(obj):
    """The one dataset of a reader's output (Xdmf3 may wrap it in a multiblock)."""
    while obj is not None and obj.IsA("vtkMultiBlockDataSet"):
        assert obj.GetNumberOfBlocks() == 1
        obj = obj.GetBlock(0)
    return obj


@pytest.mark.parametrize("module,name", [("vtkIOXdmf3", "vtkXdmf3Reader"),
                                         ("vtkIOXdmf2", "vtkXdmfReader")])
def test_vtk_reads_the_snapshot_index(tmp_path, monkeypatch, module, name):
    run = tmp_path / "run"
    _write_run(run)
    monkeypatch.chdir(tmp_path)  # the DataItem paths resolve against the .xdmf, not the cwd
    reader = _reader(module, name)()
    reader.SetFileName(str(run / io.XDMF_NAME))
    reader.UpdateInformation()
    info = reader.GetOutputInformation(0)
    assert info.Has(SDDP.TIME_STEPS())
    assert list(info.Get(SDDP.TIME_STEPS())) == TIMES

    snaps = io.read_run(run)
    for k in (1, 3):
        reader.UpdateTimeStep(TIMES[k])
        out = _leaf(reader.GetOutputDataObject(0))
        assert out.GetNumberOfPoints() == N
        with h5py.File(snaps.paths[k], "r") as f:
            assert float(f.attrs["t"]) == TIMES[k]
            want = {key: f[key][()] for key, obj in f.items() if isinstance(obj, h5py.Dataset)}
        pts = vtk_to_numpy(out.GetPoints().GetData())
        np.testing.assert_array_equal(pts[:, :2], want["x"])
        np.testing.assert_array_equal(pts[:, 2], 0.0)
        pd = out.GetPointData()
        names = {pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())}
        assert names == set(want) - {"x"}
        for key, value in want.items():
            if key == "x":
                continue
            got = vtk_to_numpy(pd.GetArray(key))
            if value.ndim == 2:  # a vector: padded to 3 components for ParaView
                assert got.shape == (N, 3), key
                np.testing.assert_array_equal(got[:, :2], value, err_msg=key)
                np.testing.assert_array_equal(got[:, 2], 0.0, err_msg=key)
            else:
                assert got.shape == (N,), key
                assert got.dtype.kind == value.dtype.kind, key  # ids stay integers
                np.testing.assert_array_equal(got, value, err_msg=key)
