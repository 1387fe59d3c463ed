"""Array namespaces for writing a formula once and evaluating it on scalars, arrays or
Exudyn symbolic expressions (the rig builds the symbolic namespace).

A namespace provides ``abs, sin, cos, exp, tanh, cosh, sqrt, minimum, maximum, sign``,
``mod(a, b)`` (the remainder of a / b with the sign of a, C's ``fmod`` as Exudyn's) and
``where(condition, a, b)`` (``a`` where the condition holds, else ``b``).
"""
import math
from types import SimpleNamespace

import numpy as np

#: Plain Python floats: the fastest choice inside a scipy right-hand side.
SCALAR = SimpleNamespace(abs=abs, sin=math.sin, cos=math.cos, exp=math.exp, tanh=math.tanh, cosh=math.cosh,
                         sqrt=math.sqrt, minimum=min, maximum=max,
                         sign=lambda x: float((x > 0) - (x < 0)), mod=math.fmod,
                         where=lambda c, a, b: a if c else b)

#: numpy arrays (the default of the formulas).
NUMPY = SimpleNamespace(abs=np.abs, sin=np.sin, cos=np.cos, exp=np.exp, tanh=np.tanh, cosh=np.cosh,
                        sqrt=np.sqrt, minimum=np.minimum, maximum=np.maximum, sign=np.sign, mod=np.fmod,
                        where=np.where)
