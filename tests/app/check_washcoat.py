#!/usr/bin/python3
"""Checks a washcoat run folder: the mass balance injected = deposited + suspended + left holds
exactly (integer volume units and counts) on every row of washcoat_series.csv, washcoat.json says
so and agrees with the last row, deposit.csv lists the deposited particles and profile.csv adds
up to them. Usage: check_washcoat.py RUNDIR [MIN_INJECTED]"""
import csv
import json
import sys

run = sys.argv[1]
min_injected = int(sys.argv[2]) if len(sys.argv) > 2 else 1
rows = list(csv.DictReader(open(f"{run}/washcoat_series.csv")))
assert rows, "washcoat_series.csv has no rows"
for r in rows:
    n = {k: int(float(r[k])) for k in ("injected", "deposited", "suspended", "left")}
    v = {k: int(float(r[k + "_volume_units"])) for k in ("injected", "deposited", "suspended", "left")}
    assert n["injected"] == n["deposited"] + n["suspended"] + n["left"], ("count", r)
    assert v["injected"] == v["deposited"] + v["suspended"] + v["left"], ("volume", r)
    assert int(float(r["in_wall_volume_units"])) <= v["deposited"], r
j = json.load(open(f"{run}/washcoat.json"))
assert j["mass_balance_exact"] is True, j
last = rows[-1]
assert j["injected"]["count"] == int(float(last["injected"])) >= min_injected, (j["injected"], last)
assert j["deposited"]["count"] + j["suspended"]["count"] + j["left_through_outlet"]["count"] == \
    j["injected"]["count"], j
deposits = list(csv.DictReader(open(f"{run}/deposit.csv")))
assert len(deposits) == j["deposited"]["count"], (len(deposits), j["deposited"])
assert all(d["location"] in ("in_wall", "on_wall") for d in deposits)
inwall = sum(1 for d in deposits if d["location"] == "in_wall")
assert (inwall == 0) == (j["in_wall_fraction"] == 0), (inwall, j["in_wall_fraction"])
profile = list(csv.DictReader(open(f"{run}/profile.csv")))
total = sum(float(p["deposit_volume_m3"]) for p in profile)
assert abs(total - j["deposited"]["volume_m3"]) <= 1e-6 * max(total, 1e-30), (total, j["deposited"])
assert j["permeability_clean_m2"] > 0, j
print(f"washcoat run {run}: {len(rows)} rows, balance exact; injected {j['injected']['count']}, "
      f"deposited {j['deposited']['count']} ({inwall} in the wall), left "
      f"{j['left_through_outlet']['count']}; k_clean {j['permeability_clean_m2']:.3g} m^2")
