"""``rig fit``: identify (Fc, Fs, vs, sigma2) of eq. (5) from a CSV of friction-velocity points.

The CSV has a header row; two columns are used, velocity (m/s) and friction (force in N, or
friction coefficient: the parameters come out in the same unit). By default the columns are
found by name (``v``, ``velocity``, ``v_m_s`` ... and ``F``, ``friction``, ``mu`` ...);
``--columns v,F`` names them. The output folder gets ``fit.json`` (robust and plain
least-squares parameters with 95 % confidence intervals), ``fit.png`` (data, both fits,
residuals, weights) and ``residuals.csv``.
"""
from __future__ import annotations

import os

import numpy as np

from models.friction_fit import FitError, FitResult, check_fit, fit_stribeck
from models.friction_materials import material_set
from models.friction_table import read_curve
from models.lugre import steady_friction
from models.parameters import ParameterError
from rig.output import atomic_write_bytes, check_replaceable, save_figure, staged_folder, write_json

#: What a fit writes: an output folder holding only these is an earlier fit (replaced).
FILES = ("fit.json", "fit.png", "residuals.csv")


class FitFileError(ParameterError):
    """The CSV file cannot be used (missing file or columns, non-numbers, NaN, too few rows)."""


def read_points(path: str | os.PathLike, columns: tuple[str, str] | None = None):
    """Read (v, F) from a CSV file (:func:`models.friction_table.read_curve`, the one reader of a
    measured curve); a clear :class:`FitFileError` on bad input.

    Returns
    -------
    v, F : arrays; names : (velocity column, friction column)
    """
    try:
        v, F, names = read_curve(path, columns)
    except ParameterError as e:
        hint = "; name them with --columns V,F" if "cannot find a velocity column" in str(e) else ""
        raise FitFileError(f"{e}{hint}") from None
    if v.size < 5:
        raise FitFileError(f"{path}: {v.size} data row(s); fitting Fc, Fs, vs, sigma2 needs at "
                           f"least 5")
    speeds = np.unique(np.abs(v[v != 0]))
    if speeds.size < 5:
        raise FitFileError(f"{path}: the points lie at {speeds.size} distinct speed(s) |v|; fitting Fc, Fs, vs, "
                           "sigma2 needs at least 5")
    if not np.ptp(F) > 0:
        raise FitFileError(f"{path}: the friction column '{names[1]}' is constant ({F[0]:g}): it shows no "
                           "Stribeck drop and no viscous slope to fit")
    return v, F, names


def _figure(v, F, robust: FitResult, plain: FitResult, names):
    """Data, both fits with the robust parameters and intervals, and the residuals."""
    from rig.figures import new_figure

    fig, axes = new_figure(2, 1, width=8, height=6.5, sharex=True,
                           gridspec_kw={"height_ratios": [2, 1]})
    ax = axes[:, 0]
    nz = v != 0.0           # the fit leaves out v = 0, where sgn(v) is not defined
    v, F = v[nz], F[nz]
    vv = np.linspace(v.min(), v.max(), 800)
    vv = np.where(vv == 0, np.nan, vv)
    if vv[0] < 0 < vv[-1]:  # break the line at the jump of sgn(v)
        vv = np.insert(vv, np.searchsorted(vv, 0.0), np.nan)
    zero_w = robust.weights == 0
    ax[0].plot(v[~zero_w], F[~zero_w], "o", ms=4, color="#1f77b4", label="data")
    ax[0].plot(v[zero_w], F[zero_w], "x", ms=7, color="#d62728", label="weight 0 (outlier)")
    ax[0].plot(vv, steady_friction(vv, **robust.params), "-", color="#2ca02c",
               label="robust LM (bisquare)")
    ax[0].plot(vv, steady_friction(vv, **plain.params), "--", color="#ff7f0e",
               label="plain least squares")
    p = robust.params
    txt = "\n".join(f"{k} = {p[k]:.4g}  [{robust.ci95[k][0]:.4g}, {robust.ci95[k][1]:.4g}]"
                    for k in p)
    ax[0].text(0.02, 0.03, txt, transform=ax[0].transAxes, fontsize=8, family="monospace",
               va="bottom", bbox=dict(fc="white", alpha=0.8, lw=0))
    ax[0].set(ylabel=f"{names[1]} [the file's unit]", title="eq. (5) fitted to the data (95 % intervals)")
    ax[0].legend(fontsize=8, loc="upper right")
    nz = v != 0
    ax[1].plot(v[nz], robust.residuals, "o", ms=3, color="#2ca02c", label="robust residuals")
    ax[1].plot(v[nz], plain.residuals, ".", ms=3, color="#ff7f0e", label="plain residuals")
    ax[1].axhline(0, color="k", lw=0.8)
    ax[1].set(xlabel=f"{names[0]} [m/s]", ylabel="data - fit [the file's unit]")
    ax[1].legend(fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _rig_settings(params: dict) -> dict:
    """The ``--set`` line that simulates the fitted lining, or why the rig would refuse it
    (a fit is unconstrained: e.g. sigma2 < 0 when the data show no viscous rise)."""
    line = " ".join(f"--set {k}={v:.6g}" for k, v in params.items())
    try:
        material_set("NBR").updated({k: float(v) for k, v in params.items()})
    except ParameterError as e:
        return {"rig_settings": None, "rig_settings_note": f"not simulable as fitted: {e}"}
    return {"rig_settings": line, "rig_settings_note": "for `rig run lugre-...`: friction in N per N of "
            "normal load Fn (coefficients), or in N with --set Fn=1"}


def fit_file(path: str | os.PathLike, out: str | os.PathLike,
             columns: tuple[str, str] | None = None) -> dict:
    """Fit eq. (5) to the points in ``path``; write fit.json, fit.png, residuals.csv in ``out``.

    Returns the summary (also in fit.json). Bad files raise :class:`FitFileError`; an ``out``
    that is a file, the input, or a folder holding anything but an earlier fit raises
    :class:`rig.output.OutputError` before the fit.
    """
    check_replaceable(out, FILES, inputs=[path])  # never over the input or another folder
    v, F, names = read_points(path, columns)
    try:
        robust = fit_stribeck(v, F, robust=True)
        check_fit(robust, v, F)
        plain = fit_stribeck(v, F, robust=False)
    except FitError as e:
        raise FitFileError(f"{path}: {e}") from None
    summary = {"file": str(path), "columns": {"velocity": names[0], "friction": names[1]},
               "model": "F(v) = (Fc + (Fs - Fc) exp(-(v/vs)^2)) sgn(v) + sigma2 v  (eq. 5)",
               "units": "Fc, Fs in the friction column's unit; vs in the velocity column's; "
                        "sigma2 = friction unit per velocity unit",
               "robust": robust.as_dict(), "plain_least_squares": plain.as_dict(),
               **_rig_settings(robust.params)}
    with staged_folder(out, FILES) as folder:
        write_json(folder / "fit.json", summary)
        save_figure(_figure(v, F, robust, plain, names), folder / "fit.png")
        nz = v != 0
        lines = ["v,F,fit_robust,residual_robust,weight,residual_plain"]
        lines += [f"{a:.9g},{b:.9g},{c:.9g},{d:.9g},{w:.4g},{e:.9g}" for a, b, c, d, w, e in zip(
            v[nz], F[nz], F[nz] - robust.residuals, robust.residuals, robust.weights,
            plain.residuals)]
        atomic_write_bytes(folder / "residuals.csv", ("\n".join(lines) + "\n").encode())
    return summary
