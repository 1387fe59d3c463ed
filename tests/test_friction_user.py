"""A user's own friction law (models/friction_user.py) and the probe every law passes
(models/friction_probe.py): loaded from a file or given from Python, refused with the point named."""
import hashlib

import numpy as np
import pytest

from models import friction_laws as fl
from models.friction_probe import LawRefused, estimate_rates, probe, steady_state
from models.friction_user import UserLaw, UserStateLaw, as_law, load_law, records_on
from models.numerics import NUMPY, SCALAR
from models.parameters import ParameterError

LAWS_PY = '''
import math


def falling(v, N, xp):
    """mu falls from 0.4 to 0.25 with speed (written with xp: it compiles)."""
    return N * (0.25 + 0.15 * xp.exp(-xp.abs(v) / 0.05)) * xp.tanh(v / 1e-4)


def falling_math(v, N, xp):
    """The same law with math and a branch: it runs as a callback only."""
    s = math.tanh(v / 1e-4)
    return N * (0.25 + 0.15 * math.exp(-abs(v) / 0.05)) * s if v != 0 else 0.0


def frozen(v, N, xp):
    """math.tanh takes a symbol as a float: recorded, it would keep the value it had then."""
    return N * 0.3 * math.tanh(v / 1e-4)


def wrong_way(v, N, xp):
    return -0.3 * N * xp.tanh(v / 1e-4)


def nan_at_speed(v, N, xp):
    return N * 0.3 * xp.tanh(v / 1e-4) if abs(v) < 1.0 else float("nan")


def not_vanishing(v, N, xp):
    return (0.3 * N + 0.01) * xp.tanh(v / 1e-4)


def raises(v, N, xp):
    return 1.0 / (v - v)


def two_args(v, N):
    return v


class Bristles:
    """Dahl-like bristles, deflection 3 um at steady state."""
    sigma0 = 1e5

    def rate(self, z, v, N, xp):
        return v - xp.abs(v) * z * self.sigma0 / 0.3

    def force(self, z, v, N, xp):
        return N * self.sigma0 * z


class Pump:
    def rate(self, z, v, N, xp):
        return v + xp.abs(v) * z * 1e5

    def force(self, z, v, N, xp):
        return N * 1e5 * z


class Backwards:
    def rate(self, z, v, N, xp):
        return v - xp.abs(v) * z * 1e5

    def force(self, z, v, N, xp):
        return -N * 1e5 * z


class NeedsArgs:
    def __init__(self, k):
        self.k = k


stribeck = __import__("models.friction_laws", fromlist=["Stribeck"]).Stribeck(Fc=0.2, Fs=0.4)
'''


@pytest.fixture
def laws_py(tmp_path):
    path = tmp_path / "my_laws.py"
    path.write_text(LAWS_PY)
    return path


def test_a_users_law_from_a_file_runs_compiled_and_as_a_callback_with_the_same_numbers(laws_py):
    from rig.engine import ESYM, esym

    law, callback = load_law(f"{laws_py}:falling"), load_law(f"{laws_py}:falling_math")
    assert isinstance(law, UserLaw) and law.kind == "static" and not law.has_state
    v = np.linspace(-2.0, 2.0, 401)
    assert np.allclose([callback.force(float(x), 3.0, SCALAR) for x in v], law.force(v, 3.0, NUMPY),
                       rtol=1e-15, atol=0)
    sym = {k: esym.Real(k, 0.0) for k in ("v", "N", "z")}

    def evaluate(expr, values):
        for k, x in values.items():
            sym[k].SetValue(x)
        return expr.Evaluate()

    assert records_on(law, ESYM, sym, evaluate, 2.0, 0.1) == (True, "")
    assert records_on(callback, ESYM, sym, evaluate, 2.0, 0.1) == (
        False, "recording raised TypeError: bad operand type for abs(): 'exudyn.exudynCPP.symbolic.Real'")
    ok, why = records_on(load_law(f"{laws_py}:frozen"), ESYM, sym, evaluate, 2.0, 0.1)
    assert not ok and why.startswith("the recorded force gives") and "froze a value" in why
    assert probe(law, 2.0, 0.1).max_ratio == pytest.approx(0.4, rel=0.01)
    record = law.provenance()
    assert record == {"law": "user", "kind": "static", "name": "my_laws.py:falling", "file": str(laws_py.resolve()),
                      "source_sha256": hashlib.sha256(laws_py.read_bytes()).hexdigest()}


def test_a_users_law_from_python():
    def mine(v, N, xp):
        return 0.3 * N * xp.tanh(v / 1e-3)

    law = as_law(mine)
    assert law.name == "test_a_users_law_from_python.<locals>.mine" and law.provenance()["source_sha256"]
    assert law.force(1.0, 2.0) == pytest.approx(0.6)
    assert law.stiff_rates(2.0, 0.1, 0.5)[f"{law.name} slope"] == pytest.approx(0.6 / 1e-3 / 0.5, rel=0.01)
    assert as_law(fl.LuGre()) == fl.LuGre() and as_law("coulomb", mu=0.2) == fl.Coulomb(mu=0.2)


def test_a_users_state_law(laws_py):
    law = load_law(f"{laws_py}:Bristles")
    assert isinstance(law, UserStateLaw) and law.has_state
    report = probe(law, 2.0, 0.1)
    for v, N, z, F in report.steady:          # steady deflection 0.3/sigma0, force 0.3 N sgn v
        assert z == pytest.approx(np.sign(v) * 3e-6, rel=1e-12) and F == pytest.approx(0.3 * N * np.sign(v))
    dahl = fl.Dahl(sigma0=1e5, Fc=0.3)        # the same law, built in: the same numbers and stiffness
    assert steady_state(law, 0.05, 2.0) == pytest.approx(steady_state(dahl, 0.05, 2.0), rel=1e-14)
    stated, measured = dahl.stiff_rates(2.0, 0.1, 1.0), law.stiff_rates(2.0, 0.1, 1.0)
    assert measured["my_laws.py:Bristles relaxation"] == pytest.approx(stated["sigma0"], rel=1e-6)


@pytest.mark.parametrize("name,match", [
    ("wrong_way", r"F = 0\.0006 N at v = -1 m/s, N = 0\.002 N pushes along the slip"),
    ("nan_at_speed", r"force = nan at v = -1 m/s, N = 0 N \(not finite\)"),
    ("not_vanishing", r"\|F\| = 0\.01 N at v = -1 m/s, N = 0 N exceeds 0 N = 10 x N"),
    ("raises", r"force raised ZeroDivisionError at v = -1 m/s, N = 0 N"),
    ("Pump", r"'my_laws.py:Pump' is not dissipative: from z = 0 at v = -0\.0001 m/s, N = 0 N the state grows"),
    ("Backwards", r"F = 2 N at v = -0\.0001 m/s, N = 2 N, z = -1e-05 m \(steady state\) is not dissipative")])
def test_the_probe_refuses_a_bad_law_naming_the_point(laws_py, name, match):
    with pytest.raises(LawRefused, match=match):
        probe(load_law(f"{laws_py}:{name}"), 2.0, 0.1)


@pytest.mark.parametrize("law", [c() for n, c in fl.LAWS.items() if n != "tabulated"]
                         + [fl.Tabulated(v=[0, 0.01, 0.1, 1], mu=[0, 0.5, 0.3, 0.2], v_eps=0.0)], ids=str)
def test_every_built_in_law_passes_the_probe(law):
    report = probe(law, 2.35, 0.0126)
    assert 0 < report.max_ratio <= 0.6 and report.points >= 140
    assert (len(report.steady) > 0) == law.has_state


def test_a_law_refused_by_range_is_not_probed_wrongly():
    """A LuGre set that pumps energy in steady sliding does not exist (sigma2 >= 0, Fs >= Fc):
    the parameter ranges hold it out; a law built around them is caught by the probe."""
    class Flipped(fl.LuGre):
        def force(self, z, v, N, xp=NUMPY):
            return -super().force(z, v, N, xp)
    with pytest.raises(LawRefused, match="not dissipative"):
        probe(Flipped(), 1.0, 0.1)


@pytest.mark.parametrize("spec,match", [
    ("{path}:nope", "defines no 'nope'; it defines: falling, falling_math, frozen"),
    ("{path}:two_args", r"called as law\(v_rel, N, xp\); its signature is two_args\(v, N\)"),
    ("{path}:NeedsArgs", r"built without arguments; my_laws.py:NeedsArgs\(\) raised TypeError"),
    ("{dir}/missing.py:f", "missing.py: no such file"),
    ("{dir}:f", "given as FILE.py:NAME"),
    ("{path}", "given as FILE.py:NAME"),
    ("{dir}/folder.py:f", "not a regular file"),
    ("{dir}/syntax.py:f", r"syntax.py, line 1: expected ':'"),
    ("{dir}/fails.py:f", "fails.py: running it raised RuntimeError: no licence here")])
def test_the_loader_refuses_a_bad_file_in_one_line(laws_py, spec, match):
    folder = laws_py.parent
    (folder / "folder.py").mkdir()
    (folder / "syntax.py").write_text("def f(v, N, xp)\n    return v\n")
    (folder / "fails.py").write_text("raise RuntimeError('no licence here')\n")
    with pytest.raises(ParameterError, match=match) as e:
        load_law(spec.format(path=laws_py, dir=folder))
    assert "\n" not in str(e.value)


def test_a_built_in_law_may_stand_in_a_users_file(laws_py):
    law = load_law(f"{laws_py}:stribeck")
    assert law == fl.Stribeck(Fc=0.2, Fs=0.4)


def test_measured_stiffness_sees_a_jump():
    """A law with the exact sign has no finite slope: the measured rate is huge, so the step
    check refuses it rather than run it."""
    law = as_law(lambda v, N, xp: 0.3 * N * xp.sign(v))
    assert estimate_rates(law, 1.0, 0.1, 1.0)[f"{law.name} slope"] > 1e8
