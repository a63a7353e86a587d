"""Calibration of the MK-R kinetics to a Pop plot, once per explosive (docs/method.md §4.1).

``detsph calibrate mk --explosive tatb-1.91|hmx-1.86 --out DIR`` adjusts the growth constant
k and the hot-spot exponent m of the explosive's MK-R set (P*, nu and the completion term kept)
so that the problem-2 run distances at three screen velocities match a target Pop plot
log10 P = a - b log10 x*:
- TATB-based (1.91): the detsph Pop plot of the LX-17 ignition-and-growth model (a model
  reference; pass its ``pop_fits.json`` with ``--target``), since no TATB data is available;
- HMX-based (1.86): the PBX 9404 fit of Gibbs & Popolato (experimental, ``detsph/data``).

Each iteration runs the three points and takes one Gauss-Newton step on the log residuals
r_i = log10 x*_target(P_i) - log10 x*_model(P_i) with the model's own sensitivities,
d log10 x* / d log10 k = -1 and d log10 x* / d m = -(1/3) log10((P_i - P*)/P_ref)
(t* ~ 1/(k ((P - P*)/P_ref)^(m/3) P^nu), docs/method.md §4.1).  These sensitivities are
approximate, so a step need not descend: the iteration with the smallest RMS is the result.
The result (values, residuals, RMS) is written to ``DIR/calibration.json``; the material
file is then edited by hand, so the calibration is recorded and reviewed rather than applied
silently.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from ..errors import DeckError
from ..materials import get as get_material
from ..plots import reference_fits
from .executor import Executor
from .p2 import P2_EXPLOSIVES, study_p2

TARGET_VELOCITIES = {"tatb-1.91": (0.72, 0.9, 1.15), "hmx-1.86": (0.3, 0.5, 0.75)}


def target_curve(explosive: str, target: Path | None):
    """(x*(P) function, (a, b) of its power-law fit, description) of the Pop plot to
    calibrate to: the PBX 9404 fit for HMX; for TATB the I&G points of a study (``target``:
    its folder or pop_fits.json), interpolated log-log (the model Pop plot is curved: its
    points, not its straight-line fit, are the reference)."""
    if explosive == "hmx-1.86":

        ref = reference_fits(["PBX 9404"])[0]
        a, b = float(ref["a"]), float(ref["b"])
        return (lambda p: 10 ** ((a - np.log10(p)) / b)), (a, b), \
            f"experiment: {ref['material']}, {ref['source']}"
    if target is None:
        raise DeckError("calibrate tatb-1.91: pass --target DIR of a `detsph study p2 --set "
                        "kinetics=['ig-lx17-1997']` run (the model reference)")

    folder = Path(target)
    folder = folder.parent if folder.is_file() else folder
    with (folder / "pop_plot.csv").open() as f:
        rows = [r for r in csv.DictReader(f) if r["kinetics"] == "ig-lx17-1997"]
    pts = sorted((float(r["P_GPa"]), float(r["xstar_mm"])) for r in rows
                 if math.isfinite(float(r["xstar_mm"])))
    lp = np.log10([q[0] for q in pts])
    lx = np.log10([q[1] for q in pts])
    fit = json.loads((folder / "pop_fits.json").read_text())["fits"]["ig-lx17-1997"]
    return (lambda p: 10 ** np.interp(np.log10(p), lp, lx)), (fit["a"], fit["b"]), \
        f"model reference: detsph I&G LX-17 Pop plot ({folder}), points interpolated"


def calibrate_mk(out: Path, explosive: str = "tatb-1.91", target: Path | None = None,
                 n: int = 1500, iterations: int = 3, progress: bool = False,
                 executor: Executor | None = None) -> dict:
    """Fit k and m of the explosive's MK-R set (see the module docstring).  The iterations
    depend on each other; the three points of one iteration are independent and ``executor``
    runs them (``study_p2``)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    curve, (a, b), desc = target_curve(explosive, target)
    material = P2_EXPLOSIVES[explosive]["kinetics"]["mk"]
    mk = get_material(material).burn.params
    k, m = float(mk["k"]), float(mk["m"])
    p_star, p_ref = float(mk["P_star"]), float(mk["P_ref"])
    history = []
    velocities = TARGET_VELOCITIES[explosive]
    for it in range(iterations + 1):
        sets = [f"explosive={explosive}", "kinetics=['mk']",
                f"velocities={list(velocities)}", f"resolution.n={n}",
                f"materials.he.burn.k={k!r}", f"materials.he.burn.m={m!r}"]
        rows = study_p2(out / f"iter{it}", sets, progress=progress, executor=executor)
        p = np.array([r["P_GPa"] for r in rows])
        xs = np.array([r["xstar_mm"] for r in rows])
        x_t = curve(p)
        ok = np.isfinite(xs) & (xs > 0)
        # a point that did not detonate in the sample counts as x* = 2 x the sample length
        xs_eff = np.where(ok, xs, 2 * 45.0)
        r = np.log10(x_t) - np.log10(xs_eff)
        rms = float(np.sqrt(np.mean(r ** 2)))
        history.append({"iteration": it, "k": k, "m": m, "P_GPa": p.tolist(),
                        "xstar_mm": xs.tolist(), "xstar_target_mm": x_t.tolist(),
                        "log10_residual": r.tolist(), "rms_log10": rms})
        if it == iterations or rms < 0.02:
            break
        jac = np.column_stack([-np.ones_like(p), -np.log10(np.maximum(p - p_star, 1e-3)
                                                            / p_ref) / 3.0])
        step, *_ = np.linalg.lstsq(jac, r, rcond=None)
        k *= 10 ** float(np.clip(step[0], -1.0, 1.0))
        m = float(np.clip(m + step[1], 0.3, 20.0))
    best = min(history, key=lambda h: h["rms_log10"])  # Gauss-Newton need not descend
    result = {"explosive": explosive, "material": material, "target": desc,
              "target_fit": {"a": a, "b": b}, "resolution_n": n,
              "calibrated": {"k": best["k"], "m": best["m"]},
              "best_iteration": best["iteration"],
              "fixed": {"P_star_GPa": p_star, "nu": float(mk["nu"])},
              "rms_log10_xstar": best["rms_log10"], "history": history}
    (out / "calibration.json").write_text(json.dumps(result, indent=1, default=float))
    return result


def format_result(res: dict) -> str:
    last = res["history"][res.get("best_iteration", -1)]
    lines = [f"MK-R calibration of {res['material']} to {res['target']}",
             f"  target fit: log10 P = {res['target_fit']['a']:.4f} - "
             f"{res['target_fit']['b']:.4f} log10 x*",
             f"  k = {res['calibrated']['k']:.6g} 1/us, m = {res['calibrated']['m']:.6g} "
             f"(P* = {res['fixed']['P_star_GPa']:g} GPa, nu = {res['fixed']['nu']:g} fixed), "
             f"n = {res['resolution_n']}",
             f"  RMS log10 x* error: {res['rms_log10_xstar']:.4f} "
             f"(x* within a factor {10 ** res['rms_log10_xstar']:.3f})"]
    for p, x, xt in zip(last["P_GPa"], last["xstar_mm"], last["xstar_target_mm"],
                        strict=True):
        ratio = x / xt if math.isfinite(x) else float("nan")
        lines.append(f"    P = {p:6.2f} GPa: x* = {x:7.3f} mm, target {xt:7.3f} mm, "
                     f"ratio {ratio:.3f}")
    return "\n".join(lines)
