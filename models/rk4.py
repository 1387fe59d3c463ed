"""The classical RK4 step of a numba-compiled right-hand side ``rates(c, s, out)``, in place,
for the generic integrators (``models.lyapunov``, ``models.shooting``); the stand's kernels
have their own on 10-tuples (``models.lab_stand_batched.rk4_step``)."""
import numba


@numba.njit
def rk4_step(rates, c, s, h, k1, k2, k3, k4, tmp):
    """Advance ``s`` by one step ``h`` in place; ``k1`` ... ``tmp`` are work arrays of its size."""
    rates(c, s, k1)
    for j in range(s.size):
        tmp[j] = s[j] + 0.5 * h * k1[j]
    rates(c, tmp, k2)
    for j in range(s.size):
        tmp[j] = s[j] + 0.5 * h * k2[j]
    rates(c, tmp, k3)
    for j in range(s.size):
        tmp[j] = s[j] + h * k3[j]
    rates(c, tmp, k4)
    for j in range(s.size):
        s[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
