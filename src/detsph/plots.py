"""Figures a physicist wants from a run: pressure profiles against the exact solution,
particle field maps."""

from __future__ import annotations

import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def pressure_profiles(curves, exact, p_cj: float, path: Path, title: str) -> Path:
    """Pressure against x: ``curves`` = [(label, x, p)], ``exact`` = [(label, x, p)], with the
    CJ pressure as a horizontal line (the paper's figures 1 and 2)."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for label, x, p in exact:
        ax.plot(x, p, "k-", lw=1.2, label=label)
    for label, x, p in curves:
        ax.plot(x, p, lw=1.0, label=label)
    ax.axhline(p_cj, color="grey", ls=":", lw=1, label=f"P_CJ = {p_cj:.2f} GPa")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("p (GPa)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def field_map(snap, field: str, path: Path, title: str = "", fronts=(), grey=None) -> Path:
    """Particles coloured by a field (W, rho, p, |v|, ...) at their positions; ``fronts``:
    (label, x, y) curves drawn over them (e.g. the detonation and shock fronts); ``grey``: a
    mask of particles drawn in grey instead (inert material on a W map)."""
    val = np.hypot(snap.v[:, 0], snap.v[:, 1]) if field == "v" else snap[field]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    span = np.ptp(snap.x, axis=0)
    size = max(0.2, 2e4 / max(len(val), 1))
    col = np.ones(len(val), bool) if grey is None else ~np.asarray(grey, bool)
    if grey is not None and (~col).any():
        ax.scatter(snap.x[~col, 0], snap.x[~col, 1], c="0.75", s=size, marker="s",
                   linewidths=0, label="inert")
    sc = ax.scatter(snap.x[col, 0], snap.x[col, 1], c=val[col], s=size, marker="s",
                    linewidths=0, cmap="viridis")
    fig.colorbar(sc, ax=ax, label=field)
    for (label, fx, fy), style in zip(fronts, ("r-", "k--", "m:"), strict=False):
        ax.plot(fx, fy, style, lw=1.2, label=label)
    if len(fronts) or grey is not None:
        ax.legend(loc="upper right", fontsize=7, framealpha=0.6, markerscale=6)
    if span[1] > 0 and span[0] / span[1] < 20:
        ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(title or f"{field} at t = {snap.t:.4g} us", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def reference_fits(names=None) -> list[dict]:
    """Rows of the shipped experimental Pop-plot fits (``detsph/data/popplot_fits.csv``)."""
    path = Path(__file__).parent / "data" / "popplot_fits.csv"
    with path.open() as f:
        rows = list(csv.DictReader(f))
    return [r for r in rows if names is None or r["material"] in names]


def pop_plot(rows, fits, reference, path: Path, title: str) -> Path:
    """log-log run distance against input pressure: detsph points and power-law fits per
    kinetics; experimental fits from ``detsph/data`` where the explosive has them."""
    fig, ax = plt.subplots(figsize=(6.5, 5))
    labels = sorted({r["kinetics"] for r in rows})
    for k, label in enumerate(labels):
        r = [q for q in rows if q["kinetics"] == label]
        p = np.array([q["P_GPa"] for q in r])
        x = np.array([q["xstar_mm"] for q in r])
        name = {"ig-lx17-1997": "model reference: I&G LX-17 1997 (detsph)",
                "ig-lx14": "detsph, I&G LX-14 set on an HMX proxy EOS [unv]",
                "mk": "detsph, MK-R (our reconstruction)"}.get(label, f"detsph, {label}")
        ax.loglog(p, x, "os^"[k % 3], label=name)
        if label in fits:
            a, b = fits[label]["a"], fits[label]["b"]
            pp = np.geomspace(np.nanmin(p), np.nanmax(p), 50)
            ax.loglog(pp, 10 ** ((a - np.log10(pp)) / b), "--", lw=1,
                      label=f"{label} fit: log P = {a:.3f} - {b:.3f} log x*")
    refs = reference_fits(reference) if reference else []
    for ref, style in zip(refs, ("k-", "k-.", "k:"), strict=False):
        a, b = float(ref["a"]), float(ref["b"])
        pp = np.geomspace(2.0, 10.0, 50)
        ax.loglog(pp, 10 ** ((a - np.log10(pp)) / b), style, lw=1,
                  label=f"experiment, {ref['material']} (Gibbs & Popolato)")
    ax.set_xlabel("input pressure P (GPa)")
    ax.set_ylabel("run distance to detonation x* (mm)")
    ax.set_title(title)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def verification_figure(path: Path, title: str, xlabel: str, names, curves: dict, exact):
    """One panel per field: each code's profile (label -> (x, fields)) against the exact one
    (x, fields); returns the file name."""
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 2.6 * len(names)), squeeze=False)
    for k, name in enumerate(names):
        ax = axes[k, 0]
        ax.plot(exact[0], exact[1][k], "k-", lw=1.2, label="exact")
        for label, (x, fs) in curves.items():
            ax.plot(x, fs[k], ".", ms=2, label=label)
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[0, 0].set_title(title)
    axes[-1, 0].set_xlabel(xlabel)
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path).name


def front_histories(hists: dict, path: Path, title: str) -> Path:
    """Detonation and shock front positions on the axis, and the burned fraction of the
    acceptor, against time, one line per variant (columns t, x_det, x_shock, burned)."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for k, (name, h) in enumerate(hists.items()):
        col = f"C{k}"
        a1.plot(h[:, 0], h[:, 1], "-", color=col, label=f"{name}: detonation (W = 1/2)")
        a1.plot(h[:, 0], h[:, 2], "--", color=col, label=f"{name}: shock (p = 1 GPa)")
        a2.plot(h[:, 0], h[:, 3], "-", color=col, label=name)
    a1.set_xlabel("t (us)")
    a1.set_ylabel("front x on the axis (mm)")
    a1.legend(fontsize=7)
    a2.set_xlabel("t (us)")
    a2.set_ylabel("burned mass fraction of the acceptor")
    a2.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path
