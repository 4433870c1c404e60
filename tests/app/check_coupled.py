#!/usr/bin/env python3
"""check_coupled.py OUTDIR STEPS RHO_P RHO_F G [adaptive]: checks the bodies.csv of a coupled run of one
sphere released at rest (tests/app/cases/coupled_tiny.toml).

- bodies.csv has the documented header and one row per body at t = 0 and after every step;
- the sphere sinks: z decreases and vz < 0 after the first step (it is heavier than the fluid);
- an independent bound: released from rest, it is never faster than a drag-free body with the
  buoyancy-reduced gravity, |vz| <= (1 - rho_f / rho_p) g t (drag and added mass only slow it);
- series.csv has a row per step, and the fields snapshot holds the solid fraction grid (adaptive:
  the run writes VDB only; the caller checks its grids with vdb_print)."""
import csv
import os
import sys

HEADER = ("time,id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,hydro_fx,hydro_fy,hydro_fz,hydro_tx,"
          "hydro_ty,hydro_tz,contact_fx,contact_fy,contact_fz,contact_tx,contact_ty,contact_tz")


def main():
    out, steps = sys.argv[1], int(sys.argv[2])
    rho_p, rho_f, g = (float(a) for a in sys.argv[3:6])
    with open(os.path.join(out, "bodies.csv")) as f:
        header = f.readline().strip()
    assert header == HEADER, f"bodies.csv header: {header}"
    rows = list(csv.DictReader(open(os.path.join(out, "bodies.csv"))))
    assert len(rows) == steps + 1, f"{len(rows)} rows, expected {steps + 1}"
    assert all(r["id"] == "0" for r in rows), "one body, id 0"
    t = [float(r["time"]) for r in rows]
    z = [float(r["z"]) for r in rows]
    vz = [float(r["vz"]) for r in rows]
    assert t[0] == 0 and all(b > a for a, b in zip(t, t[1:])), f"times not increasing: {t}"
    assert vz[0] == 0, "released at rest"
    assert all(v < 0 for v in vz[1:]), f"vz must be < 0 after the first step: {vz}"
    assert z[-1] < z[0], f"the sphere must sink: z {z[0]} -> {z[-1]}"
    bound = (1 - rho_f / rho_p) * g
    for ti, v in zip(t, vz):
        assert -v <= 1.01 * bound * ti + 1e-12, f"|vz| = {-v} at t = {ti} above {bound * ti}"
    series = list(csv.DictReader(open(os.path.join(out, "series.csv"))))
    assert len(series) == steps, f"series.csv: {len(series)} rows"
    assert "body_courant" in series[0] and "dem_substeps" in series[0]
    if sys.argv[6:7] != ["adaptive"]:
        xmf = open(os.path.join(out, "fields_00000.xmf")).read()
        assert 'Attribute Name="solid"' in xmf, "no solid fraction in the fields"
    assert os.path.getsize(os.path.join(out, "fields_00000.vdb")) > 0
    print(f"coupled run OK: z {z[0]:.5f} -> {z[-1]:.5f} m, vz {vz[-1]:.5f} m/s at t = {t[-1]:.4f} s "
          f"(bound {-bound * t[-1]:.5f})")


if __name__ == "__main__":
    main()
