"""The readings of Table 1's units and the pre-sliding ratio bound (docs/lugre.md)."""
import math
import warnings
from functools import partial

import numpy as np
import pytest

from models.friction_materials import lugre_from_set, material_set
from models.lugre_oscillator import Drive, Oscillator
from models.lugre_readings import (
    READINGS,
    apply_reading,
    load_from_presliding,
    presliding_displacement,
    presliding_ratio_bound,
    reading_set,
)
from models.parameters import ParameterError
from rig.lugre import studies
from rig.lugre.parameters import PRESLIDING_SET
from rig.lugre.readings import CLAIMS, readings_table, study_with_readings, table_lines
from rig.lugre.rig import simulate_model
from rig.study import RunRequest, no_options


def _slow_ramp_displacement(Fn: float, alpha: float) -> float:
    """The rig: force rising to alpha Fs Fn over 1 s on a free 1 kg mass (bristle period
    20 ms: quasi-static); the displacement reached."""
    model = lugre_from_set(material_set("NBR", Fn=Fn))
    run = simulate_model(model, Oscillator(1.0, 0.0, 0.0), Drive("force", u_rate=alpha * model.Fs),
                         1.0, dt_out=1e-3)
    return float(run["x_m"][-1])


@pytest.mark.parametrize("Fn", [1.0, 400.0])
def test_presliding_ratio_bound_holds_in_the_rig(Fn):
    x_low, x_high = _slow_ramp_displacement(Fn, 0.1), _slow_ramp_displacement(Fn, 0.9)
    bound = presliding_ratio_bound(0.1, 0.9)
    assert bound == pytest.approx(math.log(0.1) / math.log(0.9))
    assert x_high / x_low == pytest.approx(bound, rel=0.02)   # measured: independent of the load
    assert x_high / x_low > 9.0 > 4.0                        # linear spring 9; the paper's 4 is out
    assert x_low == pytest.approx(presliding_displacement(0.1, 0.1799, Fn, 1e5), rel=0.02)


def test_bound_never_below_the_linear_spring():
    for a_low, a_high in [(0.05, 0.1), (0.1, 0.5), (0.3, 0.99), (0.01, 0.02)]:
        assert presliding_ratio_bound(a_low, a_high) > a_high / a_low
    with pytest.raises(ParameterError, match="alpha_low"):
        presliding_ratio_bound(0.9, 0.1)


def test_readings_load_with_sources():
    for name in READINGS:
        ps = reading_set(name)
        assert ps["Fn"] > 0 and ps["sigma1"] >= 0
        assert all(ps.parameter(k).source and ps.parameter(k).unit for k in ps)
    assert reading_set("presliding-load")["Fn"] == pytest.approx(load_from_presliding())
    assert 380 < load_from_presliding() < 410                       # the issue's ~390 N
    lab = reading_set("lab-shaft")
    assert lab["Fn"] == pytest.approx(7850 * 9.81 * math.pi * 0.05 ** 2 / 4 * 2.0)
    assert lab["m"] == pytest.approx(lab["Fn"] / 9.81 / 2)
    assert reading_set("lab-shaft", span=4.0)["Fn"] == pytest.approx(2 * lab["Fn"])
    assert reading_set("lab-shaft-sigma1-per-load")["sigma1"] == pytest.approx(0.02 * lab["Fn"])
    passive = lugre_from_set(material_set("NBR").updated(sigma1=reading_set("printed-passive")["sigma1"]))
    assert passive.passivity_margin() == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ParameterError, match="known: printed"):
        reading_set("no-such")
    with pytest.raises(ParameterError, match="cannot set Fn"):
        reading_set("lab-shaft", Fn=3.0)
    with pytest.raises(ParameterError, match="span"):
        reading_set("lab-shaft", span=-1.0)


def test_apply_reading_keeps_other_values():
    ps = apply_reading(PRESLIDING_SET, "lab-shaft")
    assert ps["Fn"] == pytest.approx(reading_set("lab-shaft")["Fn"])
    assert ps["m"] == pytest.approx(reading_set("lab-shaft")["m"])
    assert "reading lab-shaft" in ps.parameter("Fn").source
    assert ps["sigma0"] == PRESLIDING_SET["sigma0"] and ps["Fs"] == PRESLIDING_SET["Fs"]


def test_every_reading_runs_in_the_presliding_table():
    req = RunRequest(PRESLIDING_SET, no_options(), duration=0.6, quick=True,
                     progress=lambda f, m="": None)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        main = studies.presliding(req).measured
        table = readings_table("lugre-presliding", studies.presliding, req, main)
    assert [r["statement"] for r in table["rows"]] == [c.label for c in CLAIMS["lugre-presliding"]]
    by = {r["statement"]: r for r in table["rows"]}
    x01 = by["max x, alpha 0.1, 100 rpm [mm]"]["values"]
    assert set(x01) == {"as run", *READINGS}
    assert x01["as run"] == pytest.approx(x01["printed"])          # the default is the printed reading
    # displacement scales with the load: 396 N vs 1 N
    assert x01["presliding-load"] / x01["printed"] == pytest.approx(load_from_presliding(), rel=0.1)
    assert "presliding-load" in by["max x, alpha 0.1, 100 rpm [mm]"]["matching_readings"]
    ratio = by["ratio alpha 0.9 / 0.1"]
    assert ratio["matching_readings"] == []                         # no reading gives the paper's 4
    assert all(v > 9.0 for v in ratio["values"].values())
    assert len(table_lines(table)) == len(table["rows"])
    assert np.isfinite(table["readings"]["lab-shaft"]["Fn"])


def test_readings_switch():
    run = partial(study_with_readings, "lugre-presliding", studies.presliding)
    with pytest.raises(ParameterError, match="readings = 0.5 must be 0"):
        run(RunRequest(PRESLIDING_SET.updated(readings=0.5), no_options(), quick=True))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        off = run(RunRequest(PRESLIDING_SET.updated(readings=0), no_options(), duration=0.3, quick=True,
                             progress=lambda f, m="": None))
    assert "readings" not in off.measured and "readings" not in off.figures
