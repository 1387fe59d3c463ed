"""Paper 002 (2023), sec. 5.3 (Fig. 7): pre-sliding displacement of a mass (1 kg, chosen) on
the NBR lining under F_u = alpha Fs sin(omega t), alpha = 0.1, 0.5, 0.9, omega = 100, 200,
300 rpm; friction force against displacement, the last of two load cycles.

The experiment's defaults are this set-up (Table 1 NBR, 1 kg, two cycles).

Run: `python scenarios/lugre_presliding.py [--out DIR] [--quick] [--set NAME=VALUE]` (default: runs/).
"""
from _run import main

if __name__ == "__main__":
    main("lugre-presliding", {},
         lambda s: f"{s['measured']['max_displacement_um_alpha0.1_100rpm']} and "
                   f"{s['measured']['max_displacement_um_alpha0.9_100rpm']} um (alpha 0.1, 0.9)")
