#!/usr/bin/python3
"""Checks scripts/rheology_models.py against the tables of shared/reference/suspension_viscosity.md:
the phi_m(r_p) row of Mueller et al. (2011) (smooth particles) and the sphere values table
(Einstein, Batchelor 6.2, Krieger-Dougherty phi_m = 0.64 and 0.58, Maron-Pierce phi_m = 0.656),
each to the 3 decimals printed there; plus a few properties of the formulas (rough fit, symmetry in
log r_p, dilute limit, divergence at phi_m, array input). Prints every measured value; exit 1 on
any failure.

usage: /usr/bin/python3 tests/scripts/test_rheology_models.py
"""
import os
import sys

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "scripts"))
import rheology_models as rm  # noqa: E402

# suspension_viscosity.md, "phi_m smooth" row.
PHI_M_TABLE = {0.04: 0.284, 0.1: 0.427, 0.2: 0.532, 0.5: 0.631, 1: 0.656, 2: 0.631, 3.3: 0.585,
               4.7: 0.541, 9.2: 0.441, 14: 0.374, 22: 0.303}

# suspension_viscosity.md, "Values for spheres": phi -> (Einstein, Batchelor 6.2, KD 0.64, KD 0.58,
# MP 0.656).
SPHERE_TABLE = {0.10: (1.250, 1.312, 1.312, 1.316, 1.392),
                0.20: (1.500, 1.748, 1.821, 1.846, 2.070),
                0.30: (1.750, 2.308, 2.751, 2.875, 3.396),
                0.40: (2.000, 2.992, 4.803, 5.455, 6.566)}
SPHERE_MODELS = (("Einstein", rm.einstein),
                 ("Batchelor 6.2", rm.batchelor),
                 ("KD phi_m=0.64", lambda p: rm.krieger_dougherty(p, 0.64)),
                 ("KD phi_m=0.58", lambda p: rm.krieger_dougherty(p, 0.58)),
                 ("MP phi_m=0.656", lambda p: rm.maron_pierce(p, 0.656)))

failures = []


def check(name, ok, detail):
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {detail}")
    if not ok:
        failures.append(name)


def check_3dp(name, value, table):
    # "to the 3 decimals printed": the value rounds to the tabulated number.
    check(name, abs(value - table) <= 5e-4 + 1e-12, f"{value:.5f} (table {table:.3f})")


def main():
    print("-- phi_m(r_p), smooth (Mueller et al. 2011)")
    for r_p, table in PHI_M_TABLE.items():
        check_3dp(f"mueller_phi_m({r_p})", rm.mueller_phi_m(r_p), table)

    print("-- sphere values")
    for phi, row in SPHERE_TABLE.items():
        for (label, f), table in zip(SPHERE_MODELS, row):
            check_3dp(f"{label} at phi={phi:.2f}", f(phi), table)

    print("-- properties")
    v = rm.mueller_phi_m(1.0, smooth=False)
    check("rough phi_m(1) = 0.55", abs(v - 0.55) < 1e-12, f"{v:.6f}")
    v = rm.mueller_phi_m(10.0, smooth=False)
    check("rough phi_m(10) = 0.55 exp(-1/2)", abs(v - 0.55 * np.exp(-0.5)) < 1e-12, f"{v:.6f}")
    a, b = rm.mueller_phi_m(5.0), rm.mueller_phi_m(0.2)
    check("phi_m(r_p) = phi_m(1/r_p)", abs(a - b) < 1e-12, f"{a:.6f} vs {b:.6f}")
    v = rm.batchelor_green(0.1)
    check("Batchelor-Green at 0.1 = 1.326", abs(v - 1.326) < 1e-12, f"{v:.6f}")
    eps = 1e-6
    slopes = {label: (f(eps) - 1.0) / eps for label, f in SPHERE_MODELS[:4]}
    slopes["Batchelor-Green"] = (rm.batchelor_green(eps) - 1.0) / eps
    for label, s in slopes.items():
        check(f"{label}: d eta_r / d phi at 0 = 2.5", abs(s - 2.5) < 1e-4, f"{s:.6f}")
    s = (rm.maron_pierce(eps, 0.656) - 1.0) / eps
    check("Maron-Pierce: d eta_r / d phi at 0 = 2 / phi_m", abs(s - 2 / 0.656) < 1e-4,
          f"{s:.6f} (2/phi_m = {2 / 0.656:.6f})")
    v = rm.krieger_dougherty(0.3, 0.6, intrinsic=3.0)
    check("KD with [eta] = 3", abs(v - 0.5 ** -1.8) < 1e-12, f"{v:.6f}")
    for label, v in (("KD at phi = phi_m", rm.krieger_dougherty(0.64, 0.64)),
                     ("KD above phi_m", rm.krieger_dougherty(0.7, 0.64)),
                     ("MP above phi_m", rm.maron_pierce(0.7, 0.656))):
        check(f"{label} is inf", np.isinf(v), f"{v}")
    phis = np.array([0.1, 0.2, 0.3, 0.4])
    arr = rm.krieger_dougherty(phis, 0.64)
    check("array input", isinstance(arr, np.ndarray) and arr.shape == (4,)
          and np.allclose(arr, [rm.krieger_dougherty(p, 0.64) for p in phis]), f"{arr}")
    arr = rm.mueller_phi_m(np.array(list(PHI_M_TABLE)))
    check("mueller_phi_m array input", np.allclose(np.round(arr, 3), list(PHI_M_TABLE.values())),
          f"{np.round(arr, 3)}")
    check("scalar input gives float", isinstance(rm.einstein(0.1), float), type(rm.einstein(0.1)))

    if failures:
        print(f"{len(failures)} check(s) failed: {', '.join(failures)}")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
