#!/usr/bin/python3
"""Relative viscosity correlations for suspensions of rigid, neutrally buoyant, non-Brownian particles.

eta_r = eta_suspension / eta_fluid as a function of the solid volume fraction phi, as tabulated in
shared/reference/suspension_viscosity.md. Every function takes a float or an array (anything numpy
can broadcast) and returns a float for scalar input, an ndarray otherwise. The packing-limited
laws (Krieger-Dougherty, Maron-Pierce) return inf for phi >= phi_m, where they diverge.

    import rheology_models as rm
    rm.maron_pierce(0.3, rm.mueller_phi_m(9.2))

References:
    Einstein, A. (1906), Ann. Phys. 19:289; correction (1911), Ann. Phys. 34:591.
    Batchelor, G. K. (1977), J. Fluid Mech. 83:97.
    Batchelor, G. K. & Green, J. T. (1972), J. Fluid Mech. 56:401.
    Krieger, I. M. & Dougherty, T. J. (1959), Trans. Soc. Rheol. 3:137.
    Maron, S. H. & Pierce, P. E. (1956), J. Colloid Sci. 11:80.
    Mueller, S., Llewellin, E. W. & Mader, H. M. (2011), Geophys. Res. Lett. 38:L13316; fit
    parameters as restated in Mader, Llewellin & Mueller (2013), J. Volcanol. Geotherm. Res. 257:135.
"""
import numpy as np

INTRINSIC_SPHERE = 2.5
"""Intrinsic viscosity [eta] of rigid spheres (Einstein)."""

PHI_M_SPHERES = (0.58, 0.64)
"""Range of the maximum packing fraction of monodisperse spheres used with Krieger-Dougherty
(non-Brownian shear: 0.58-0.62; random close packing 0.64)."""

MUELLER_FIT = {True: (0.656, 1.08), False: (0.55, 1.00)}
"""Mueller et al. (2011) fit (phi_m1, b) of phi_m(r_p), keyed by smooth (True) / rough (False)."""


def _out(x):
    """A 0-d result as a Python float, anything else as an ndarray."""
    x = np.asarray(x, dtype=float)
    return float(x) if x.ndim == 0 else x


def einstein(phi):
    """Einstein (1906, 1911): eta_r = 1 + 2.5 phi.

    The exact dilute limit for rigid spheres (no particle interactions); use it as a check only
    for phi <= 0.05."""
    phi = np.asarray(phi, dtype=float)
    return _out(1.0 + INTRINSIC_SPHERE * phi)


def _quadratic(phi, c2):
    phi = np.asarray(phi, dtype=float)
    return _out(1.0 + INTRINSIC_SPHERE * phi + c2 * phi * phi)


def batchelor(phi):
    """Batchelor (1977): eta_r = 1 + 2.5 phi + 6.2 phi^2.

    O(phi^2) correction for Brownian spheres in weak flow (hydrodynamic plus Brownian stresses)."""
    return _quadratic(phi, 6.2)


def batchelor_green(phi):
    """Batchelor & Green (1972): eta_r = 1 + 2.5 phi + 7.6 phi^2.

    O(phi^2) correction for spheres in pure straining flow. (Non-Brownian simple shear has an
    O(phi^2) coefficient of about 5-5.2, which has no closed form.)"""
    return _quadratic(phi, 7.6)


def _packing_law(phi, phi_m, exponent):
    """(1 - phi/phi_m)^(-exponent), inf for phi >= phi_m."""
    phi = np.asarray(phi, dtype=float)
    phi_m = np.asarray(phi_m, dtype=float)
    if np.any(phi_m <= 0):
        raise ValueError("phi_m must be positive")
    exponent = np.asarray(exponent, dtype=float)
    base = 1.0 - phi / phi_m
    with np.errstate(divide="ignore", invalid="ignore"):
        value = np.where(base > 0, np.power(np.where(base > 0, base, 1.0), -exponent), np.inf)
    return _out(value)


def krieger_dougherty(phi, phi_m, intrinsic=INTRINSIC_SPHERE):
    """Krieger & Dougherty (1959): eta_r = (1 - phi/phi_m)^(-[eta] phi_m).

    intrinsic: the intrinsic viscosity [eta] (2.5 for spheres, which recovers Einstein as phi -> 0).
    Spheres: phi_m = 0.58-0.64 (non-Brownian shear: 0.58-0.62). inf for phi >= phi_m."""
    return _packing_law(phi, phi_m, np.asarray(intrinsic, dtype=float) * np.asarray(phi_m, dtype=float))


def maron_pierce(phi, phi_m):
    """Maron & Pierce (1956): eta_r = (1 - phi/phi_m)^(-2).

    Mueller et al. (2011) fit suspensions of every particle shape with this law and phi_m as the
    only parameter (see mueller_phi_m). inf for phi >= phi_m."""
    return _packing_law(phi, phi_m, 2.0)


def mueller_phi_m(r_p, smooth=True):
    """Maximum packing fraction against particle aspect ratio, Mueller et al. (2011):

        phi_m(r_p) = phi_m1 * exp(-(log10 r_p)^2 / (2 b^2))

    r_p: aspect ratio, long / short axis for rods (r_p > 1), thickness / diameter for platelets
    (r_p < 1), 1 for spheres. smooth=True: phi_m1 = 0.656, b = 1.08 (smooth particles);
    smooth=False: phi_m1 = 0.55, b = 1.00 (rough particles). Fit parameters as restated in
    Mader et al. (2013)."""
    r_p = np.asarray(r_p, dtype=float)
    if np.any(r_p <= 0):
        raise ValueError("aspect ratio r_p must be positive")
    phi_m1, b = MUELLER_FIT[bool(smooth)]
    return _out(phi_m1 * np.exp(-np.log10(r_p) ** 2 / (2.0 * b * b)))


if __name__ == "__main__":
    print("phi    Einstein  Batchelor  KD(0.64)  KD(0.58)  MP(0.656)")
    for p in (0.1, 0.2, 0.3, 0.4):
        print(f"{p:.2f}   {einstein(p):.3f}     {batchelor(p):.3f}      {krieger_dougherty(p, 0.64):.3f}"
              f"     {krieger_dougherty(p, 0.58):.3f}     {maron_pierce(p, 0.656):.3f}")
