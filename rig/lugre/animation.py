"""The animated LuGre rig of a run's recording: the mass on its spring, or the shaft in its
bearing, with the bristles of the LuGre contact drawn with their deflection z magnified.

Drawn from the run's signals (:mod:`models.lugre_oscillator`: ``x_m`` or ``theta_rad``,
``sliding_velocity_m_s``, ``z_m``, ``friction_force_N``) at
:data:`rig.recording.FRAME_RATE` frames per simulated second, in a 2D view (y down).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import rerun as rr

from rig import recording as rec_

BLUE, GREY, BRISTLE = (70, 130, 220), (150, 150, 150), (120, 200, 120)
N_BRISTLES = 7


def stuck(run) -> np.ndarray:
    """Where the contact sticks: |sliding velocity| below 1 % of its largest value (and below
    1 mm/s), as a mask on ``run.time_s``."""
    v = np.abs(run["sliding_velocity_m_s"])
    return v < min(1e-3, 0.01 * float(v.max()) if len(v) else 0.0)


@dataclass(frozen=True)
class Scene:
    """What is drawn for a run, in the drawing's units (m for the mass, journal radii for the
    shaft): the body, its size and the view's bounds."""

    body: str          # "mass" or "shaft"
    size: float        # block width (mass) or journal radius (shaft)
    x_range: tuple
    y_range: tuple


def scene(run) -> Scene | None:
    """The scene of ``run``, or None when its signals do not describe a body (no ``z_m``)."""
    if "z_m" not in run.signals:
        return None
    if run.context.get("body") == "shaft":
        return Scene("shaft", 1.0, (-1.9, 1.9), (-1.5, 1.75))
    x = _position(run)
    b = 0.6 * max(float(np.ptp(x)), 0.02)
    return Scene("mass", b, (float(x.min()) - 0.9 * b, float(x.max()) + 2.2 * b), (-1.3 * b, 0.55 * b))


def view(sc: Scene, root: str = "/mechanism", name: str = ""):
    """The 2D view of the scene drawn under ``root``."""
    what = "shaft in its bearing" if sc.body == "shaft" else "mass on its spring (seen from its end)"
    return rec_.mechanism_view(root, name or f"{what}; bristle deflection magnified; red: stuck",
                               sc.x_range, sc.y_range)


def _spring_end(run) -> np.ndarray:
    """Position of the spring's driven end (m or rad): Omega t with the pull drive, else 0."""
    omega = run.params["Omega"] if run.context.get("drive") == "pull" and "Omega" in run.params else 0.0
    return omega * run.time_s


def _position(run) -> np.ndarray:
    """The mass's position (m) seen from the spring's driven end (0 with the velocity drive)."""
    return (run["x_m"] - _spring_end(run)) if "x_m" in run.signals else np.zeros(len(run.time_s))


def _gain(run, length: float) -> float:
    """Magnification that draws the largest |z| as 60 % of ``length``."""
    return 0.6 * length / max(float(np.max(np.abs(run["z_m"]))), 1e-15)


def animate(rec, run, root: str = "/mechanism") -> None:
    """Log the animated body of ``run`` under ``root`` (nothing if :func:`scene` has none)."""
    sc = scene(run)
    if sc is None:
        return
    idx = rec_.frame_indices(run.time_s)
    (_shaft if sc.body == "shaft" else _mass)(rec, run, sc, idx, stuck(run)[idx], root)


def _colors(stuck_frames: np.ndarray) -> np.ndarray:
    return np.where(stuck_frames[:, None], rec_.rgba(rec_.STICK_COLOR), rec_.rgba(BLUE))


def _mass(rec, run, sc: Scene, idx: np.ndarray, stuck_frames: np.ndarray, root: str) -> None:
    """The mass on the surface, its spring to the driven end, the bristles under it; seen
    from the spring's driven end (the pull drive's end moves at Omega)."""
    t = run.time_s[idx]
    b = sc.size
    h, gap = 0.45 * b, 0.25 * b
    x_all = _position(run)
    x = x_all[idx]
    end = np.full(len(t), 1.3 * b)
    z = run["z_m"][idx]
    # the surface and marks travelling with it, as seen from the spring's end
    v_body = np.gradient(x_all, run.time_s) if len(run.time_s) > 1 else np.zeros(len(run.time_s))
    v_surface = v_body - run["sliding_velocity_m_s"]
    travel = np.concatenate([[0.0], np.cumsum(0.5 * (v_surface[1:] + v_surface[:-1]) * np.diff(run.time_s))])[idx]
    lo, hi = sc.x_range
    rec.log(f"{root}/surface", rr.LineStrips2D([[[lo, 0.0], [hi, 0.0]]], colors=[GREY], radii=[-2.0]),
            static=True)
    rec_.send_marks(rec, f"{root}/surface/marks", t, (lo, hi), (0.0, 0.08 * b), (hi - lo) / 24, travel,
                    colors=[GREY], radii=[-1.0])
    # the mass, red while stuck
    rec_.send_translation(rec, f"{root}/mass", t, np.column_stack([x, np.full(len(t), -gap - h / 2)]))
    rec.log(f"{root}/mass/body", rr.Boxes2D(half_sizes=[[b / 2, h / 2]], radii=[-2.0]), static=True)
    rec.send_columns(f"{root}/mass/body", indexes=rec_.time_column(t),
                     columns=rr.Boxes2D.columns(colors=_colors(stuck_frames)))
    rec.log(f"{root}/mass/label", rr.Points2D([[0.0, -0.1 * h]], radii=[0.0001], colors=[BLUE],
                                                 labels=["mass m"], show_labels=True), static=True)
    # bristles: roots on the surface under the mass, tips on the mass, tilted by gain * z
    gain = _gain(run, gap)
    offsets = np.linspace(-0.4 * b, 0.4 * b, N_BRISTLES)
    roots = np.stack([x[:, None] + offsets[None, :] - gain * z[:, None], np.zeros((len(t), N_BRISTLES))], -1)
    tips = np.stack([x[:, None] + offsets[None, :], np.full((len(t), N_BRISTLES), -gap)], -1)
    rec_.send_strips(rec, f"{root}/bristles", t, np.stack([roots, tips], axis=2), colors=[BRISTLE], radii=[-1.5])
    _label(rec, f"{root}/bristles/label", [0.5 * (lo + hi), 0.3 * b],
           f"bristles: z x{gain:.3g} (largest |z| {1e6 * np.max(np.abs(run['z_m'])):.3g} µm)")
    if run.context.get("drive") == "velocity":   # no body: the surface slides under a held block
        _label(rec, f"{root}/mass/held", [0.0, -0.75 * h], "held; the surface slides at v(t)")
        _friction_arrow(rec, f"{root}/friction", run, idx, t, np.column_stack([x, np.full(len(t), -gap)]),
                        [1.0, 0.0], 0.8 * b)
        return
    # the spring from the mass to its driven end
    rec_.send_strips(rec, f"{root}/spring", t, np.stack(
        [np.column_stack([x + b / 2, np.full(len(t), -gap - h / 2)]),
         np.column_stack([end, np.full(len(t), -gap - h / 2)])], axis=1),
        colors=[(230, 200, 60)], radii=[-1.5], labels=["spring k"], show_labels=True)
    rec_.send_strips(rec, f"{root}/spring/end", t, np.stack(
        [np.column_stack([end, np.full(len(t), -gap - h)]), np.column_stack([end, np.full(len(t), -gap)])], axis=1),
        colors=[GREY], radii=[-3.0])
    _friction_arrow(rec, f"{root}/friction", run, idx, t, np.column_stack([x, np.full(len(t), -gap)]), [1.0, 0.0],
                    0.8 * b)


def _shaft(rec, run, sc: Scene, idx: np.ndarray, stuck_frames: np.ndarray, root: str) -> None:
    """The journal turning by theta, the driven end of its torsional spring, the bristles of
    the bearing under it."""
    t = run.time_s[idx]
    theta = (run["theta_rad"] if "theta_rad" in run.signals else np.zeros(len(run.time_s)))[idx]
    end = _spring_end(run)[idx]
    z = run["z_m"][idx]
    R, gap = 1.0, 0.22
    rec.log(f"{root}/journal", rr.Ellipses2D(half_sizes=[[R, R]], line_radii=[-2.0]), static=True)
    rec.send_columns(f"{root}/journal", indexes=rec_.time_column(t),
                     columns=rr.Ellipses2D.columns(colors=_colors(stuck_frames)))
    rec.log(f"{root}/journal/spoke", rr.LineStrips2D([[[0.0, 0.0], [R, 0.0]]], colors=[BLUE], radii=[-2.5],
                                                         labels=["journal, theta"], show_labels=True), static=True)
    rec_.send_rotation(rec, f"{root}/journal/spoke", t, -theta)   # y down: the turn reverses
    rec.log(f"{root}/driven_end", rr.LineStrips2D([[[0.0, 0.0], [1.45 * R, 0.0]]], colors=[(230, 200, 60)],
                                                     radii=[-1.0], labels=["driven end of k_s"],
                                                     show_labels=True), static=True)
    rec_.send_rotation(rec, f"{root}/driven_end", t, -end)
    # the bearing: an arc under the journal; bristles from it to the journal, tilted by gain * z
    arc = np.linspace(np.deg2rad(60), np.deg2rad(120), 30)
    rec.log(f"{root}/bearing", rr.LineStrips2D([np.column_stack([(R + gap) * np.cos(arc), (R + gap) * np.sin(arc)])],
                                                  colors=[GREY], radii=[-3.0], labels=["bearing"], show_labels=True),
            static=True)
    gain = _gain(run, gap)
    ang = np.linspace(np.deg2rad(70), np.deg2rad(110), N_BRISTLES)
    tangent = np.stack([np.sin(ang), -np.cos(ang)], -1)  # screen direction of a positive turn
    roots = (R + gap) * np.stack([np.cos(ang), np.sin(ang)], -1)[None] - gain * z[:, None, None] * tangent[None]
    tips = np.broadcast_to(R * np.stack([np.cos(ang), np.sin(ang)], -1)[None], roots.shape)
    rec_.send_strips(rec, f"{root}/bristles", t, np.stack([roots, tips], axis=2), colors=[BRISTLE], radii=[-1.5])
    _label(rec, f"{root}/bristles/label", [-0.9, 1.45],
           f"bristles: z x{gain * (run.params['r'] if 'r' in run.params else 1.0):.3g} "
           f"(largest |z| {1e6 * np.max(np.abs(run['z_m'])):.3g} µm)")
    _friction_arrow(rec, f"{root}/friction", run, idx, t, np.tile([0.0, R], (len(t), 1)), [1.0, 0.0], 0.8)


def _friction_arrow(rec, entity: str, run, idx, t, origins, direction, length: float) -> None:
    """The friction force on the body at the contact (-F along the sliding ``direction``),
    ``length`` at its largest value."""
    f = run["friction_force_N"][idx]
    scale = length / max(float(np.max(np.abs(run["friction_force_N"]))), 1e-15)
    rec.log(entity, rr.Arrows2D.from_fields(colors=[(255, 190, 90)], labels=["friction"],
                                                           show_labels=True), static=True)
    rec.send_columns(entity, indexes=rec_.time_column(t), columns=rr.Arrows2D.columns(
        origins=origins, vectors=-scale * f[:, None] * np.asarray(direction, float)[None, :]))


def _label(rec, entity: str, at, text: str) -> None:
    rec.log(entity, rr.Points2D([at], radii=[0.0001], colors=[BRISTLE], labels=[text], show_labels=True), static=True)
