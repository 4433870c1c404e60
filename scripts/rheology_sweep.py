#!/usr/bin/python3
"""Parameter sweep of the virtual Couette rheometer (case.solver = "rheology").

Runs the cartesian product of the --vary lists, one `hfdib run` after the other, each into
OUT/run_NNN (NNN counts the product in order, the first --vary outermost), and collects every
run's rheology.json and the varied values into OUT/results.csv, one row per run:

    run, <varied keys>, shape, aspect_ratio, bodies, volume_fraction, cells_per_diameter,
    gap_over_diameter, particle_reynolds, eta_r, eta_r_ci95, eta_r_steady, eta_r_stresslet,
    eta_r_stresslet_ci95, steps, wall_seconds, status

eta_r is relative_viscosity.mean (wall shear stress, both walls), eta_r_ci95 its half_width;
eta_r_stresslet the particle-stresslet estimate. status: ok, skipped (kept from an earlier sweep,
--resume), failed (rc=N), no output (hfdib exited 0 without rheology.json) or bad json.

A failed run is reported (exit code and the last lines of its stderr) and the sweep goes on; the
sweep exits 1 when any run failed. results.csv is rewritten (atomically) after every run, so it
is valid while the sweep is in progress. Each run's stdout and stderr are kept in
OUT/run_NNN/hfdib.stdout and hfdib.stderr, its overrides in OUT/run_NNN/sweep_overrides.json
(checked by --resume, which refuses to reuse a run made with other overrides).

usage:
    /usr/bin/python3 scripts/rheology_sweep.py CASE.toml \\
        --vary rheometer.volume_fraction=0.05,0.1,0.2 [--vary KEY=v1,v2 ...] \\
        [--set KEY=VALUE ...] --out DIR [--hfdib build/apps/hfdib/hfdib] [--threads N] \\
        [--resume] [--dry-run]

Values go to `hfdib run --set KEY=VALUE` verbatim (TOML; bare words are taken as strings); a
list value such as [1,2,3] may hold commas.
"""
import argparse
import csv
import itertools
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_HFDIB = os.path.join(ROOT, "build", "apps", "hfdib", "hfdib")

RESULT_COLUMNS = ("shape", "aspect_ratio", "bodies", "volume_fraction", "cells_per_diameter",
                  "gap_over_diameter", "particle_reynolds", "eta_r", "eta_r_ci95", "eta_r_steady",
                  "eta_r_stresslet", "eta_r_stresslet_ci95", "steps", "wall_seconds", "status")
STDERR_TAIL = 15


def split_values(text):
    """Splits 'a,b,[1,2],"x,y"' at the commas outside brackets, braces and quotes."""
    values, depth, quote, cur = [], 0, None, ""
    for c in text:
        if quote:
            quote = None if c == quote else quote
        elif c in "\"'":
            quote = c
        elif c in "[{":
            depth += 1
        elif c in "]}":
            depth -= 1
        elif c == "," and depth == 0:
            values.append(cur.strip())
            cur = ""
            continue
        cur += c
    values.append(cur.strip())
    return values


def parse_assignment(text, option):
    key, eq, value = text.partition("=")
    key = key.strip()
    if not eq or not key:
        raise SystemExit(f"{option} '{text}': expected KEY=VALUE")
    return key, value.strip()


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("case", help="case file (TOML) with case.solver = \"rheology\"")
    p.add_argument("--vary", action="append", default=[], metavar="KEY=v1,v2,...",
                   help="a key and its values; several --vary give the cartesian product")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a key fixed for every run")
    p.add_argument("--out", required=True, metavar="DIR", help="sweep folder")
    p.add_argument("--hfdib", default=DEFAULT_HFDIB,
                   help="the hfdib executable (default: build/apps/hfdib/hfdib of this repository)")
    p.add_argument("--threads", type=int, help="worker threads of each run (hfdib --threads)")
    p.add_argument("--resume", action="store_true",
                   help="skip runs whose rheology.json already exists")
    p.add_argument("--dry-run", action="store_true", help="print the runs and exit")
    args = p.parse_args(argv)

    vary = []
    for v in args.vary:
        key, values = parse_assignment(v, "--vary")
        values = split_values(values)
        if not values or any(x == "" for x in values):
            raise SystemExit(f"--vary '{v}': empty value")
        if key in (k for k, _ in vary):
            raise SystemExit(f"--vary {key} given twice")
        vary.append((key, values))
    if not vary:
        raise SystemExit("give at least one --vary KEY=v1,v2,...")
    fixed = [parse_assignment(s, "--set") for s in args.set]
    clash = {k for k, _ in fixed} & {k for k, _ in vary}
    if clash:
        raise SystemExit(f"keys both in --set and --vary: {', '.join(sorted(clash))}")
    clash = {k for k, _ in vary} & (set(RESULT_COLUMNS) | {"run"})
    if clash:
        raise SystemExit(f"varied keys clash with results.csv columns: {', '.join(sorted(clash))}")
    if args.threads is not None and args.threads < 1:
        raise SystemExit("--threads must be >= 1")
    args.vary_list, args.fixed = vary, fixed
    return args


def plan(vary):
    """[(name, {key: value})] over the cartesian product, first key outermost."""
    keys = [k for k, _ in vary]
    combos = list(itertools.product(*(values for _, values in vary)))
    width = max(3, len(str(len(combos) - 1)))
    return [(f"run_{i:0{width}d}", dict(zip(keys, c))) for i, c in enumerate(combos)]


def command(args, varied, run_dir):
    cmd = [args.hfdib, "run", args.case]
    for k, v in list(args.fixed) + list(varied.items()):
        cmd += ["--set", f"{k}={v}"]
    cmd += ["-o", run_dir, "--log", "quiet"]
    if args.threads:
        cmd += ["--threads", str(args.threads)]
    return cmd


def overrides_of(args, fixed, varied):
    """What sweep_overrides.json records of a run."""
    return {"case": os.path.abspath(args.case), "set": fixed, "vary": varied}


def tail(path, n=STDERR_TAIL):
    try:
        with open(path, errors="replace") as f:
            lines = f.read().splitlines()
    except OSError:
        return []
    return [line for line in lines if line.strip()][-n:]


def read_result(run_dir):
    """(row fields, status) from run_dir/rheology.json, or (None, reason)."""
    path = os.path.join(run_dir, "rheology.json")
    if not os.path.exists(path):
        return None, "no output"
    try:
        with open(path) as f:
            j = json.load(f)
        wall = j.get("relative_viscosity") or {}
        stresslet = j.get("relative_viscosity_stresslet") or {}
        row = {k: j.get(k, "") for k in ("shape", "aspect_ratio", "bodies", "volume_fraction",
                                          "cells_per_diameter", "gap_over_diameter",
                                          "particle_reynolds", "steps", "wall_seconds")}
        row.update(eta_r=wall.get("mean", ""), eta_r_ci95=wall.get("half_width", ""),
                   eta_r_steady=wall.get("steady", ""), eta_r_stresslet=stresslet.get("mean", ""),
                   eta_r_stresslet_ci95=stresslet.get("half_width", ""))
        return row, "ok"
    except (OSError, ValueError, AttributeError) as e:
        return None, f"bad json ({e})"


def write_results(path, varied_keys, rows):
    """Writes rows to path through a temporary file in the same folder and os.replace."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".results.", suffix=".csv.tmp", dir=folder)
    try:
        with os.fdopen(fd, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=["run"] + varied_keys + list(RESULT_COLUMNS),
                               extrasaction="ignore")
            w.writeheader()
            for r in rows:
                w.writerow(r)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def fmt(value, spec):
    try:
        return format(float(value), spec)
    except (TypeError, ValueError):
        return "-" if value in ("", None) else str(value)


def print_table(varied_keys, rows):
    head = ["run"] + varied_keys + ["shape", "r_p", "phi", "bodies", "eta_r", "+-95%", "steady",
                                    "eta_r_str", "+-95%", "steps", "wall_s", "status"]
    body = []
    for r in rows:
        body.append([r["run"]] + [r[k] for k in varied_keys] + [
            r.get("shape", "") or "-", fmt(r.get("aspect_ratio"), ".3g"),
            fmt(r.get("volume_fraction"), ".4f"), str(r.get("bodies", "")) or "-",
            fmt(r.get("eta_r"), ".4f"), fmt(r.get("eta_r_ci95"), ".4f"),
            str(r.get("eta_r_steady", "")) or "-", fmt(r.get("eta_r_stresslet"), ".4f"),
            fmt(r.get("eta_r_stresslet_ci95"), ".4f"), str(r.get("steps", "")) or "-",
            fmt(r.get("wall_seconds"), ".1f"), r["status"]])
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]
    for line in [head, ["-" * w for w in widths]] + body:
        print("  ".join(str(x).ljust(w) for x, w in zip(line, widths)).rstrip())


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    runs = plan(args.vary_list)
    varied_keys = [k for k, _ in args.vary_list]
    if args.dry_run:
        for name, varied in runs:
            print(name, " ".join(command(args, varied, os.path.join(args.out, name))))
        return 0
    if not os.path.isfile(args.case):
        raise SystemExit(f"no case file {args.case}")
    if not (os.path.isfile(args.hfdib) and os.access(args.hfdib, os.X_OK)):
        raise SystemExit(f"no executable hfdib at {args.hfdib} (build it, or give --hfdib)")
    os.makedirs(args.out, exist_ok=True)
    results_path = os.path.join(args.out, "results.csv")
    fixed = dict(args.fixed)

    if args.resume:  # all kept runs must match the plan before anything is run or written
        for name, varied in runs:
            run_dir = os.path.join(args.out, name)
            record = os.path.join(run_dir, "sweep_overrides.json")
            if not (os.path.exists(os.path.join(run_dir, "rheology.json"))
                    and os.path.exists(record)):
                continue
            with open(record) as f:
                before = json.load(f)
            if before != overrides_of(args, fixed, varied):
                raise SystemExit(
                    f"--resume: {run_dir} was run with other settings:\n  then: "
                    f"{json.dumps(before)}\n  now:  {json.dumps(overrides_of(args, fixed, varied))}"
                    f"\nUse a new --out, or delete that run.")

    rows, failed = [], []
    t_sweep = time.time()
    try:
        for i, (name, varied) in enumerate(runs):
            run_dir = os.path.join(args.out, name)
            label = ", ".join(f"{k}={v}" for k, v in varied.items())
            overrides = overrides_of(args, fixed, varied)
            record = os.path.join(run_dir, "sweep_overrides.json")
            row = {"run": name, **varied}
            done = os.path.exists(os.path.join(run_dir, "rheology.json"))
            if args.resume and done:
                result, status = read_result(run_dir)
                print(f"[{i + 1}/{len(runs)}] {name} ({label}): skipped, rheology.json exists",
                      flush=True)
                status = "skipped" if result else status
            else:
                os.makedirs(run_dir, exist_ok=True)
                if done:  # a stale result must not pass for this run's
                    os.unlink(os.path.join(run_dir, "rheology.json"))
                with open(record, "w") as f:
                    json.dump(overrides, f, indent=1)
                cmd = command(args, varied, run_dir)
                print(f"[{i + 1}/{len(runs)}] {name} ({label}) ...", end=" ", flush=True)
                t0 = time.time()
                err_path = os.path.join(run_dir, "hfdib.stderr")
                with open(os.path.join(run_dir, "hfdib.stdout"), "w") as out, \
                        open(err_path, "w") as err:
                    rc = subprocess.call(cmd, stdout=out, stderr=err, stdin=subprocess.DEVNULL)
                dt = time.time() - t0
                if rc != 0:
                    result, status = None, f"failed (rc={rc})"
                else:
                    result, status = read_result(run_dir)
                if result:
                    print(f"eta_r = {fmt(result['eta_r'], '.4f')} +- "
                          f"{fmt(result['eta_r_ci95'], '.4f')} ({dt:.1f} s)", flush=True)
                else:
                    print(f"{status} after {dt:.1f} s", flush=True)
                    lines = tail(err_path) or tail(os.path.join(run_dir, "hfdib.stdout"))
                    print(f"    command: {' '.join(cmd)}")
                    for line in lines:
                        print(f"    | {line}")
                    if not lines:
                        print("    (no output)")
            if result:
                row.update(result)
            else:
                failed.append(name)
            row["status"] = status
            rows.append(row)
            write_results(results_path, varied_keys, rows)
    except KeyboardInterrupt:
        print(f"\ninterrupted; {len(rows)} of {len(runs)} runs in {results_path}")
        return 130

    print()
    print_table(varied_keys, rows)
    print(f"\n{len(rows)} runs in {time.time() - t_sweep:.0f} s, {len(failed)} failed"
          f"{': ' + ', '.join(failed) if failed else ''}; wrote {results_path}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
