"""The Illinois (modified regula falsi) step shared by the compiled 1-D root searches.

Every root search of the package brackets a root of a function that
*decreases* on ``[t_lo, t_hi]`` (``f(t_lo) > 0 > f(t_hi)``): the boundedness
residual along a segment of profiles (Eq. 44), the step-time families of
:mod:`vhip.stepping.timing`. Each search evaluates its own function; these two
helpers are the bracket arithmetic they share.
"""

from __future__ import annotations

from .._jit import jit


@jit(inline="always")
def secant_point(t_lo: float, f_lo: float, t_hi: float, f_hi: float) -> float:
    r"""The regula falsi point :math:`(t_{lo} f_{hi} - t_{hi} f_{lo}) / (f_{hi} - f_{lo})` of a bracket."""
    return (t_lo * f_hi - t_hi * f_lo) / (f_hi - f_lo)


@jit(inline="always")
def illinois_update(
    t: float, f: float, t_lo: float, f_lo: float, t_hi: float, f_hi: float, side: int
) -> tuple[float, float, float, float, int]:
    """Shrink the bracket of a decreasing function with the value ``f`` at ``t``.

    ``f > 0`` moves the low end, otherwise the high end; when the same end
    moves twice in a row, the other end's value is halved (Illinois), which
    keeps the convergence superlinear. ``side`` is the end moved last
    (1 low, -1 high, 0 none yet).

    Returns:
        ``(t_lo, f_lo, t_hi, f_hi, side)``, the new bracket.
    """
    if f > 0.0:
        t_lo, f_lo = t, f
        if side == 1:
            f_hi *= 0.5
        side = 1
    else:
        t_hi, f_hi = t, f
        if side == -1:
            f_lo *= 0.5
        side = -1
    return t_lo, f_lo, t_hi, f_hi, side


__all__ = ["illinois_update", "secant_point"]
