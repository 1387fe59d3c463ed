"""Units of the values in parameter files: converted to the parameter's own unit, or refused.

A parameter file may give a value with a unit (``k1 = { value = 0.4, unit = "kN/m" }``). The
value is converted to the parameter's unit (N/m) by the units library pint; a unit it does not
know, or one of another quantity (kg for a stiffness), is refused with the units accepted.

Angles need care: pint counts the radian as a number, so it would take 1 Hz for 1 rad/s and
1 rpm for 1/60 Hz * 2 pi. A conversion is therefore refused unless both units carry the same
power of an angle (rad/s <-> deg/s <-> rpm pass; Hz <-> rad/s does not). A parameter whose unit
depends on an option (``"N or N m"``) takes only one of its own units, unconverted.

pint is imported only when a file's unit differs from the parameter's (it takes a moment).
"""
from __future__ import annotations

import math
from functools import lru_cache

from models.parameters import ParameterError

#: Spellings of "no unit" (the project writes ``-`` for a dimensionless parameter).
DIMENSIONLESS = ("-", "", "1", "dimensionless")


def _spelled(unit: str) -> str:
    """The project's unit text as pint reads it: ``-`` is dimensionless, ``^`` a power."""
    unit = " ".join(unit.split())
    return "dimensionless" if unit in DIMENSIONLESS else unit.replace("^", "**")


@lru_cache(maxsize=1)
def _registry():
    import pint

    return pint.UnitRegistry()


def _angle_power(quantity) -> float:
    """The power of the radian in ``quantity``'s root units (0 for a plain rate or length)."""
    return float(dict(quantity.to_root_units().unit_items()).get("radian", 0.0))


def convert(value: float, unit: str, to_unit: str, name: str, where: str = "") -> float:
    """``value`` in ``unit`` expressed in ``to_unit`` (the parameter ``name``'s own unit);
    :class:`ParameterError` naming ``name`` (``where``: the file) and the accepted units if
    ``unit`` is unknown, of another quantity, or an angle where none belongs (or the reverse)."""
    at = f"{where}: " if where else ""
    if not isinstance(unit, str):
        raise ParameterError(f"{at}the unit of '{name}' must be text such as {to_unit!r}, got {unit!r}"[:300])
    if _spelled(unit) == _spelled(to_unit):
        return value
    own = [u.strip() for u in to_unit.split(" or ")]
    if len(own) > 1:   # the unit follows an option (body = mass or shaft): only its own units
        if unit.strip() in own:
            return value
        raise ParameterError(f"{at}'{name}' is in {to_unit} (as the option chooses); unit {unit!r} is not "
                             f"accepted: give it in {' or '.join(own)}")
    ureg = _registry()
    try:
        if len(unit) > 64:
            raise ValueError("too long")
        given, target = ureg.Quantity(float(value), _spelled(unit)), ureg.Quantity(1.0, _spelled(to_unit))
    except Exception as e:  # noqa: BLE001 - pint's parser raises many kinds; any is an unknown unit
        raise ParameterError(f"{at}'{name}': unit {unit!r} is not known ({type(e).__name__}); give it in "
                             f"{to_unit} or a unit of the same quantity (e.g. with a prefix: k, m, u)") from None
    if given.is_compatible_with(target) and _angle_power(given) != _angle_power(target):
        raise ParameterError(f"{at}'{name}' is in {to_unit}: unit {unit!r} counts angles otherwise (1 Hz is 2 pi "
                             f"rad/s, not 1 rad/s); give it in {to_unit} or a unit with the same angle (rad, deg, rpm)")
    if not given.is_compatible_with(target):
        raise ParameterError(f"{at}'{name}' is in {to_unit}: unit {unit!r} is of another quantity; give it in "
                             f"{to_unit} or a unit of the same quantity (e.g. with a prefix: k, m, u)")
    out = float(given.to(target.units).magnitude)
    if not math.isfinite(out):
        raise ParameterError(f"{at}'{name}' = {value!r} {unit} is not a finite number in {to_unit}")
    return out
