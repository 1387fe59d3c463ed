"""docs/findings_lab_stand.md: the two lasers' contrast (issue 18), its robustness over the frame,
the block's contact in stick and the issue's "Done when" checked against the runs.

Study keys (beside :mod:`rig.findings.lab_stand`'s ``c1`` ... ``c8``, the default frame):
``v<variant><n>`` case n (1-4) on a variant of the frame (:data:`VARIANTS`), ``lugre3``,
``lugre4`` cases 3, 4 with the LuGre bristles of paper 002, ``lugre6_4`` case 4 with bristles
ten times stiffer.
"""
from __future__ import annotations

from models.lab_stand_frame import K_FY, K_PX, K_PY, one_body_frame, structure_modes
from rig.findings.core import Results, Study

#: The frame variants the contrast is measured on: key -> (label, settings).
VARIANTS = {
    "s": ("stepper drive (what-if: 0.2 N s jolts at 45 deg)", {"drive": "stepper"}),
    "sn": ("stepper, jolts normal to the belt", {"drive": "stepper", "drive_jolt_deg": 90.0}),
    "sp": ("stepper, post half as stiff", {"drive": "stepper", "k_px": 0.5 * K_PX, "k_py": 0.5 * K_PY}),
    "sq": ("stepper, post 2x stiffer", {"drive": "stepper", "k_px": 2.0 * K_PX, "k_py": 2.0 * K_PY}),
    "sb": ("stepper, boards half as stiff", {"drive": "stepper", "k_fy": 0.5 * K_FY}),
    "o": ("one-body 210 Hz frame (before the structure)", one_body_frame()),
}
#: Quick form of the variant and contact studies (s): the machinery, not the result.
QUICK_S = 1.0
STUDIES = (tuple(Study(f"v{key}{n}", f"case{n}", settings, quick_duration=QUICK_S)
                 for key, (_, settings) in VARIANTS.items() for n in range(1, 5))
           + (Study("lugre3", "case3", {"friction": "lugre"}, quick_duration=QUICK_S),
              Study("lugre4", "case4", {"friction": "lugre"}, quick_duration=QUICK_S),
              Study("lugre6_4", "case4", {"friction": "lugre", "sigma0": 1e6}, quick_duration=QUICK_S)))

#: The stick-slip of cases 3 and 4 before this work (the kinematic-tree frame, 210 Hz mount):
#: ``rig run case3 case4`` on main at commit 4799ff8, 10 s, block_dominant_hz and
#: block_mean_cycle_amplitude_mm.
TODAY = {3: (3.166, 0.9771), 4: (3.206, 1.049)}

#: What the paper says of each case's figure (001 sec. 5).
PAPER = {1: "Fig. 7, pendulum: lines near 300, 600, 850 Hz (the structure), none at 100/200 Hz",
         2: "Fig. 8, pendulum: weak lines near 100 and 200 Hz",
         3: "Fig. 9, block: no high-frequency features (\"a stiffer contact\")",
         4: "Fig. 10, block: slightly higher intensity, less clarity",
         5: "Fig. 11, pendulum sweep: 11-12 Hz fading, 18 Hz coexisting",
         6: "Fig. 12, pendulum sweep, forcing: only the 18 Hz line stays",
         7: "Fig. 13, block sweep: steps 12 -> 10 -> 4 Hz",
         8: "Fig. 14, block sweep, forcing: the steps stay, smaller range"}
LINES = (300, 600, 850)


def _f(v, spec: str = ".1f") -> str:
    """``v`` formatted, or a dash where the run could not measure it (a quick form's short record)."""
    return "–" if v is None else format(v, spec)


def _levels(m: dict) -> list[str]:
    """The laser's levels above its floor (dB) at 100, 200 Hz (the line measure) and 300, 600,
    850 Hz (the structure's levels)."""
    out = [m.get("laser_line_100hz_above_floor_db"), m.get("laser_line_200hz_above_floor_db")]
    out += [m.get(f"laser_level_{f}hz_db") for f in LINES]
    return [_f(v) for v in out]


def _strongest(m: dict) -> str:
    """The three strongest lines of 250-1000 Hz: ``f (dB)``."""
    return ", ".join(f"{m[f'laser_line_{k}_hz']:.0f} ({m[f'laser_line_{k}_db']:.1f})" for k in (1, 2, 3)
                     if m.get(f"laser_line_{k}_hz") is not None)


def contrast_table(r: Results) -> str:
    """Cases 1-8 on the default frame: each observed laser's levels, its strongest structure
    lines, the stick-slip, beside the paper's statement."""
    head = ("| case | laser | 100 Hz | 200 Hz | 300 Hz | 600 Hz | 850 Hz | strongest in 250-1000 Hz, Hz (dB) | "
            "stick-slip (Hz) | amplitude (mm) | the paper |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | "
            "--- | --- |")
    rows = []
    for n in range(1, 9):
        m = r[f"c{n}"]
        laser = "pendulum" if m["observed_signal"] == "laser_arm_m" else "block"
        rows.append(f"\n| {n} | {laser} | " + " | ".join(_levels(m)) + f" | {_strongest(m)} | "
                    f"{m['block_dominant_hz']:.2f} | {m['block_mean_cycle_amplitude_mm']:.3f} | {PAPER[n]} |")
    return head + "".join(rows)


def _contrast(c1: dict, c2: dict, c3: dict, c4: dict) -> list[float]:
    """The contrast's five numbers (dB above the floor): case 1's pendulum at 300, 600, 850 Hz,
    case 3's block's strongest line in 250-1000 Hz, case 2's pendulum and case 4's block at 200 Hz."""
    return ([c1[f"laser_level_{f}hz_db"] for f in LINES] + [c3["laser_band_peak_db"]]
            + [c2["laser_line_200hz_above_floor_db"], c4["laser_line_200hz_above_floor_db"]])


def variants_table(r: Results) -> str:
    """The contrast on the default frame and on each variant (:data:`VARIANTS`)."""
    head = ("| frame | case 1 pendulum 300 / 600 / 850 Hz (dB) | case 3 block, strongest in 250-1000 Hz (dB at Hz) | "
            "case 2 pendulum 200 Hz (dB) | case 1 pendulum 200 Hz, exciter off (dB) | case 4 block 200 Hz (dB) | "
            "stick-slip case 3 / 4 (Hz) |\n| --- | --- | --- | --- | --- | --- | --- |")
    rows = [("default (calibrated structure, smooth drive)", [r[f"c{n}"] for n in range(1, 5)])]
    rows += [(label, [r[f"v{key}{n}"] for n in range(1, 5)]) for key, (label, _) in VARIANTS.items()]
    out = []
    for label, (c1, c2, c3, c4) in rows:
        v = _contrast(c1, c2, c3, c4)
        strongest = max((k for k in (1, 2, 3) if c3.get(f"laser_line_{k}_db") is not None),
                        key=lambda k: c3[f"laser_line_{k}_db"])
        peak_hz = c3[f"laser_line_{strongest}_hz"]
        out.append(f"\n| {label} | {v[0]:.1f} / {v[1]:.1f} / {v[2]:.1f} | {v[3]:.1f} at {peak_hz:.0f} | {v[4]:.1f} | "
                   f"{_f(c1['laser_line_200hz_above_floor_db'])} | {v[5]:.1f} | "
                   f"{c3['block_dominant_hz']:.2f} / {c4['block_dominant_hz']:.2f} |")
    return head + "".join(out)


def contact_table(r: Results) -> str:
    """The block's contact in stick: eq. (9) against LuGre's bristles (cases 3, 4)."""
    head = ("| contact | case | block laser 200 Hz (dB) | block 200 Hz motion (µm) | stick-slip (Hz) | amplitude (mm) "
            "| stick fraction |\n| --- | --- | --- | --- | --- | --- | --- |")
    rows = [("eq. (9) (the paper's)", "c3", 3), ("eq. (9) (the paper's)", "c4", 4),
            ("LuGre, sigma0 = 1e5 N/m per N (paper 002)", "lugre3", 3),
            ("LuGre, sigma0 = 1e5 N/m per N (paper 002)", "lugre4", 4),
            ("LuGre, sigma0 = 1e6 N/m per N (10x)", "lugre6_4", 4)]
    out = []
    for label, key, n in rows:
        m = r[key]
        out.append(f"\n| {label} | {n} | {_f(m['laser_line_200hz_above_floor_db'])} | "
                   f"{_f(m.get('block_x_synchronous_amplitude_um'), '.3f')} | {_f(m['block_dominant_hz'], '.2f')} | "
                   f"{_f(m['block_mean_cycle_amplitude_mm'], '.3f')} | {_f(m['stick_fraction'], '.2f')} |")
    return head + "".join(out)


def _criteria(c: list[dict]) -> list[tuple[str, str, str, bool]]:
    """The issue's "Done when", on cases 1-4 ``c`` (index 0: case 1): (criterion, target,
    measured, met)."""
    c1, c2, c3, c4 = c
    rows = [(f"case 1 pendulum laser, line within 10 % of {f} Hz", ">= 6 dB", f"{c1[f'laser_level_{f}hz_db']:.1f} dB",
             c1[f"laser_level_{f}hz_db"] >= 6.0) for f in LINES]
    rows.append(("case 3 block laser, strongest line in 250-1000 Hz", "< 3 dB", f"{c3['laser_band_peak_db']:.1f} dB",
                 c3["laser_band_peak_db"] < 3.0))
    rows.append(("case 2 pendulum laser, 200 Hz line", ">= 6 dB", f"{c2['laser_line_200hz_above_floor_db']:.1f} dB",
                 c2["laser_line_200hz_above_floor_db"] >= 6.0))
    b4, p2 = c4["laser_line_200hz_above_floor_db"], c2["laser_line_200hz_above_floor_db"]
    rows.append(("case 4 block laser 200 Hz below case 2 pendulum's", f"< {p2:.1f} dB", f"{b4:.1f} dB", b4 < p2))
    for n, m in ((3, c3), (4, c4)):
        f0, a0 = TODAY[n]
        df = 100.0 * (m["block_dominant_hz"] / f0 - 1.0)
        da = 100.0 * (m["block_mean_cycle_amplitude_mm"] / a0 - 1.0)
        rows.append((f"case {n} stick-slip frequency against before ({f0:g} Hz)", "within 5 %",
                     f"{m['block_dominant_hz']:.3f} Hz ({df:+.1f} %)", abs(df) <= 5.0))
        rows.append((f"case {n} stick-slip amplitude against before ({a0:g} mm)", "within 5 %",
                     f"{m['block_mean_cycle_amplitude_mm']:.3f} mm ({da:+.1f} %)", abs(da) <= 5.0))
    return rows


def done_when_table(r: Results) -> str:
    """The issue's "Done when", number by number, on the default frame and the stepper what-if."""
    default = _criteria([r[f"c{n}"] for n in range(1, 5)])
    stepper = _criteria([r[f"vs{n}"] for n in range(1, 5)])
    head = ("| criterion | target | default frame | met | stepper what-if | met |\n"
            "| --- | --- | --- | --- | --- | --- |")
    return head + "".join(f"\n| {a[0]} | {a[1]} | {a[2]} | {'yes' if a[3] else 'no'} | {b[2]} | "
                          f"{'yes' if b[3] else 'no'} |" for a, b in zip(default, stepper))


def structure_hz(case) -> str:
    """The structure's modes (Hz) of the case's parameters, named by the coordinate that moves
    most (``models.lab_stand_frame.structure_modes``), e.g. ``300 (post x), 322 (block y)``."""
    modes = structure_modes(case.parameters)
    names = [modes.coordinates[int(abs(modes.shapes[:, k]).argmax())].replace("_", " ")
             for k in range(len(modes.frequencies_hz))]
    return ", ".join(f"{f:.0f} ({n})" for f, n in zip(modes.frequencies_hz, names))


FUNCTIONS = {structure_hz.__name__: structure_hz}
TABLES = {"contrast": contrast_table, "contrast_variants": variants_table, "contact": contact_table,
          "done_when": done_when_table}
