#!/usr/bin/python3
"""Prints build/validation/summary.csv as a Markdown table (for docs/VALIDATION.md)."""
import csv
import os
import sys

path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build", "validation", "summary.csv")
with open(path) as f:
    rows = list(csv.DictReader(f))
print("| case | metric | value | reference | tolerance | passed |")
print("|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r['case']} | {r['metric']} | {float(r['value']):.4g} | {float(r['reference']):.4g} | "
          f"{float(r['tolerance']):.3g} | {r['passed']} |")
