#!/usr/bin/env bash
# Side by side with PySPH: the Taylor-Green vortex at Re = 100 on the periodic unit box, PySPH
# 1.0b2 (EDAC) and ours (`sph taylor-green`: the defaults, `--integrator heun` and
# `--integrator ab3 --cfl 0.25`) at the
# same particle count and the same physical time, one core each, one after the other, in one run.
# Prints one table.
#
# usage: bench/peers/side-by-side.sh [TF] [NX...]      (defaults: TF = 2, NX = 50 100)
#
# - PySPH is built into .peers/pysph (PYSPH_VENV) on first use by pysph-taylor-green.sh (~3 min).
# - Ours: target/release/sph if it is newer than every source file, else `cargo build --release
#   -p cli` (CARGO_BUILD_JOBS=1 unless set).
# - CPU time is the process's user + system time from /usr/bin/time, start-up included, for both.
#   Throughput is fluid particles x steps / CPU seconds: on a shared machine it is the figure to
#   compare; the wall time is printed as well.
# - Ours stops exactly at t = TF (the last step is shortened); its run length is given in velocity
#   e-folding times, so TF is passed as --efoldings TF * 8 pi^2 / Re.
# - Error norms (both printed, both from each code's final state at t = TF):
#     ours_l1 = mean_i |v_i - v_exact(x_i, t)| / (U e^{bt})      (vector error over the amplitude;
#               what `sph taylor-green` reports as velocity_l1_error)
#     pysph_l1 = mean_i | |v_i| - |v_exact| | / mean_i |v_exact|  (PySPH's example `l1`: error of the
#               speed only, over the mean exact speed)
#   For PySPH both are computed from its final particle file. For ours only ours_l1 is available
#   (the CLI writes no particle file), so the ratio is taken on ours_l1.
set -euo pipefail
cd "$(dirname "$0")/../.."
tf=${1:-2}
shift || true
nxs=("$@")
[ ${#nxs[@]} -gt 0 ] || nxs=(50 100)
export OMP_NUM_THREADS=1
venv=${PYSPH_VENV:-.peers/pysph}
export PYSPH_VENV=$venv
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "# machine: $(nproc --all) cores; load average before: $(cut -d' ' -f1-3 /proc/loadavg)"

# --- ours: binary up to date? ---
bin=target/release/sph
newer=$(find Cargo.toml Cargo.lock */Cargo.toml */src -newer "$bin" -type f \( -name "*.rs" -o -name Cargo.toml \) \
  2>/dev/null | head -1 || true)
if [ ! -x "$bin" ] || [ -n "$newer" ]; then
  echo "# building ours (${newer:-no binary} is newer)"
  CARGO_BUILD_JOBS=${CARGO_BUILD_JOBS:-1} cargo build --release -p cli >&2
fi

# --- PySPH: build on first use, then its error norms from the final particle file ---
bench/peers/pysph-taylor-green.sh 10 0.01 "$work/prebuild" >/dev/null  # builds, compiles the example

rows=$work/rows.jsonl
: > "$rows"
for nx in "${nxs[@]}"; do
  # PySPH (serial: OMP_NUM_THREADS=1, no --openmp)
  out=$work/pysph-$nx
  mkdir -p "$out"
  t0=$(date +%s.%N)
  bench/peers/pysph-taylor-green.sh "$nx" "$tf" "$out" > "$out/summary.json"
  t1=$(date +%s.%N)
  "$venv/bin/python" - "$out" "$nx" "$t0" "$t1" >> "$rows" <<'PY'
import glob, json, os, sys
import numpy as np
from pysph.solver.utils import load
out, nx, t0, t1 = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
s = json.load(open(os.path.join(out, "summary.json")))
files = [f for f in glob.glob(os.path.join(out, "run", "taylor_green_*"))
         if f.endswith((".npz", ".hdf5"))]
last = max(files, key=lambda f: int(os.path.splitext(f)[0].rsplit("_", 1)[1]))
d = load(last)
t = float(d["solver_data"]["t"])
f = d["arrays"]["fluid"]
real = f.tag == 0 if hasattr(f, "tag") else slice(None)  # real particles, no ghost copies
x, y, u, v = f.x[real], f.y[real], f.u[real], f.v[real]
b = -8 * np.pi**2 / 100.0
amp = np.exp(b * t)
ue = -amp * np.cos(2 * np.pi * x) * np.sin(2 * np.pi * y)
ve = amp * np.sin(2 * np.pi * x) * np.cos(2 * np.pi * y)
ours_l1 = float(np.mean(np.hypot(u - ue, v - ve)) / amp)
sp, spe = np.hypot(u, v), np.hypot(ue, ve)
pysph_l1 = float(np.mean(np.abs(sp - spe)) / np.mean(spe))
print(json.dumps({"code": "PySPH 1.0b2 EDAC", "nx": nx, "particles": len(x), "steps": s["steps"],
                  "t_end": t, "wall_s": t1 - t0, "cpu_s": s["cpu_s"], "ours_l1": ours_l1,
                  "pysph_l1": pysph_l1, "pysph_l1_reported": s["l1_velocity_error"]}))
PY

  # ours (one thread), the same particle count and end time: the defaults (SSP-RK3), Heun,
  # whose two evaluations per step give the same error here (the time error is far below the
  # space error at CFL 0.5), and AB3 at CFL 0.25, one evaluation per step: its steps are still
  # larger than PySPH's, so its particle-steps per second compare steps of like size
  ef=$(python3 -c "import math; print(repr($tf * 8 * math.pi**2 / 100.0))")
  for variant in "defaults|" "--integrator heun|--integrator heun" \
    "--integrator ab3 --cfl 0.25|--integrator ab3 --cfl 0.25"; do
    label=${variant%%|*}
    read -r -a extra <<< "${variant#*|}"
    out=$work/ours-$nx-${label//[^a-z0-9]/}
    mkdir -p "$out"
    t0=$(date +%s.%N)
    /usr/bin/time -f "%U %S" -o "$out/cpu.txt" "$bin" --threads 1 taylor-green --resolution "$nx" \
      --efoldings "$ef" "${extra[@]}" --json > "$out/report.json"
    t1=$(date +%s.%N)
    python3 - "$out" "$nx" "$t0" "$t1" "$label" >> "$rows" <<'PY'
import json, os, sys
out, nx, t0, t1, label = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
r = json.load(open(os.path.join(out, "report.json")))
u, s = map(float, open(os.path.join(out, "cpu.txt")).read().split()[-2:])
print(json.dumps({"code": f"ours (sph, {label})", "nx": nx, "particles": r["particles"],
                  "steps": r["steps"], "t_end": r["t_end"], "wall_s": t1 - t0, "cpu_s": u + s,
                  "ours_l1": r["velocity_l1_error"], "pysph_l1": None,
                  "stages": {st["stage"]: st["seconds"] for st in r.get("stages", [])}}))
PY
  done
done

echo "# load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$rows" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
for r in rows:
    r["ps"] = r["particles"] * r["steps"] / r["cpu_s"]
def pct(x):
    return "-" if x is None else f"{100 * x:.3f} %"
print("| code | case | particles | steps | t_end | wall time | CPU time | particle-steps/CPU-s "
      "| L1 velocity error (ours' norm) | PySPH's `l1` norm | ours/peer: particle-steps/CPU-s, error, CPU time |")
print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
for r in rows:
    ratio = "-"
    if r["code"].startswith("ours"):
        p = next(q for q in rows if q["nx"] == r["nx"] and q["code"].startswith("PySPH"))
        ratio = (f"{r['ps'] / p['ps']:.2f}x, {r['ours_l1'] / p['ours_l1']:.3f}x, "
                 f"{r['cpu_s'] / p['cpu_s']:.3f}x")
    print(f"| {r['code']} | Taylor-Green Re 100, {r['nx']}x{r['nx']} | {r['particles']:,} | "
          f"{r['steps']:,} | {r['t_end']:.4f} | {r['wall_s']:.1f} s | {r['cpu_s']:.1f} s | "
          f"{r['ps']:.3g} | {pct(r['ours_l1'])} | {pct(r['pysph_l1'])} | {ratio} |")
print()
print("JSON rows:")
for r in rows:
    print(json.dumps(r))
PY
