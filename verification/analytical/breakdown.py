"""Breakdown (initiation) pressure of a borehole in a porous rock, apart from the solver.

Plane strain, a borehole of radius a under far-field total stresses sigma_h <= sigma_H (compression positive here,
as the formulas are quoted), an initial pore pressure p0, a tensile strength T, failure where the Terzaghi effective
hoop stress at the wall, sigma_tt + p (tension positive), reaches T.
- Hubbert & Willis (1957), a non-penetrating wall (the pore pressure at the wall stays p0):
      P_b = 3 sigma_h - sigma_H + T - p0.
- Haimson & Fairhurst (1967), a penetrating wall (the pore pressure at the wall is P): the pore pressure's own total
  hoop stress at the wall is -2 eta (P - p0) (Detournay & Cheng 1988: at the wall at every time for a step, so at
  every rate), eta = alpha (1 - 2 nu) / (2 (1 - nu)):
      P_b = (3 sigma_h - sigma_H + T - 2 eta p0) / (2 - 2 eta).
Detournay & Cheng (1992) show that a point criterion at the wall gives Haimson & Fairhurst at every rate; a rate
effect needs a length (a flaw, a process zone) over which the pore pressure must penetrate.
"""


def poroelastic_stress_coefficient(alpha, nu):
    """eta = alpha (1 - 2 nu) / (2 (1 - nu))."""
    return alpha * (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))


def hubbert_willis(sigma_h, sigma_H, T, p0=0.0):
    """Pa: the breakdown pressure of a non-penetrating wall (compressive stresses positive)."""
    return 3.0 * sigma_h - sigma_H + T - p0


def haimson_fairhurst(sigma_h, sigma_H, T, alpha, nu, p0=0.0):
    """Pa: the breakdown pressure of a penetrating wall (compressive stresses positive)."""
    eta = poroelastic_stress_coefficient(alpha, nu)
    return (3.0 * sigma_h - sigma_H + T - 2.0 * eta * p0) / (2.0 - 2.0 * eta)
