#!/usr/bin/env bash
# Rotor-system Floquet benchmark (issue 9 items 2 and 4): the 4-bladed hingeless rotor of
# scripts/bench_floquet.sh (30 rotating modes per blade, mu = 0.2) as is (isolated blades, 240 states in 60-state
# segments, floquetAnalysisIdenticalBlades) and with fixed-frame states: a gimbal body (2 DOF) and the Pitt-Peters
# inflow (3 states), 247 first-order states integrated densely over 1/4 rev (floquetAnalysisCyclic).
# Variants (default tolerance 1e-6 unless named):
#   rotor4            isolated blades, Magnus (the default integrator)
#   rotor4-rk4        isolated blades, RK4 ([stability] floquet_integrator = "rk4")
#   coupled           gimbal + Pitt-Peters, Magnus
#   coupled-rk4-1e-4  gimbal + Pitt-Peters, RK4 with floquet_tolerance 1e-4 (RK4 at 1e-6 does not finish in 22 min)
#   dissimilar        gimbal + Pitt-Peters with blades of their own model ([[blade]] overlays: blades 1 and 3 with a
#                     5 % lighter and a 5 % stiffer material): three distinct blades marched and linearized, the
#                     Floquet analysis over a whole revolution (no blade symmetry), Magnus
# Each run prints the steps, times, Liouville check and, for every RK4 variant, the largest difference of its modes
# from the Magnus variant of the same run (relative to |eta|) and the number of label / coordinate mismatches.
# Usage: [ROTOR3D_BIN=path/to/rotor3d] [VARIANTS="rotor4 coupled"] [RK4_COUPLED_RUNS=1] scripts/bench_rotor_system.sh [runs]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
runs="${1:-2}"
bin="${ROTOR3D_BIN:-$here/build/rotor3d}"
variants="${VARIANTS:-rotor4 rotor4-rk4 coupled coupled-rk4-1e-4}"
rk4_coupled_runs="${RK4_COUPLED_RUNS:-1}"  # the slow variant: in the first run(s) only
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$here/scripts/bench/rotor4_floquet.toml" "$work/rotor4.toml"  # the case of scripts/bench_floquet.sh
cp "$work/rotor4.toml" "$work/coupled.toml"
cat >> "$work/coupled.toml" <<'TOML'
[body]
kind = "gimbal"
pitch_frequency_hz = 3.0
roll_frequency_hz = 4.0
damping_ratio = 0.02
pitch_inertia_kgm2 = 5.0
roll_inertia_kgm2 = 3.0
pivot_height_m = 0.3
[stability]
dynamic_inflow = true
TOML
{ cat "$work/rotor4.toml"; printf '[stability]\nfloquet_integrator = "rk4"\n'; } > "$work/rotor4-rk4.toml"
{ cat "$work/coupled.toml"; printf '[[blade]]\n[[blade]]\noverlay = "lighter.toml"\n[[blade]]\n[[blade]]\noverlay = "stiffer.toml"\n'; } > "$work/dissimilar.toml"
printf '[[material]]\nname = "alu"\ndensity = 2565.0\n' > "$work/lighter.toml"
printf '[[material]]\nname = "alu"\nE = 73.5e9\n' > "$work/stiffer.toml"
sed 's/^dynamic_inflow = true/dynamic_inflow = true\nfloquet_tolerance = 1e-4\nfloquet_integrator = "rk4"/' "$work/coupled.toml" > "$work/coupled-rk4-1e-4.toml"
for i in $(seq "$runs"); do
  for variant in $variants; do
    if [ "$variant" = coupled-rk4-1e-4 ] && [ "$i" -gt "$rk4_coupled_runs" ]; then continue; fi
    load=$(cut -d' ' -f1 /proc/loadavg)
    start=$(date +%s.%N)
    "$bin" stability "$work/$variant.toml" --quiet --threads 2 --out "$work/$variant$i"
    end=$(date +%s.%N)
    /usr/bin/python3 - "$work" "$variant" "$i" "$start" "$end" "$load" <<'PY'
import json, math, os, sys
work, variant, run, start, end, load = sys.argv[1:]
wall = float(end) - float(start)
s = json.load(open(os.path.join(work, variant + run, "summary.json")))
if "floquet" in s:
    f = s["floquet"]
    line = (f"{variant} run {run}: states {f['states']}, {f['integrator']} steps {f['steps']} (change {f['step_change']:.1e}), "
            f"linearization {f['linearization_seconds']:.1f} s, Floquet {f['floquet_seconds']:.1f} s, command wall {wall:.1f} s, load {load}")
else:
    r = s["rotor_system"]
    line = (f"{variant} run {run}: states {r['states']}, {r['integrator']} steps {r['steps']} (change {r['step_change']:.1e}), "
            f"linearization {r['linearization_seconds']:.1f} s, Floquet {r['analysis_seconds']:.1f} s, command wall {wall:.1f} s, "
            f"Liouville {r['liouville_error']:.1e}, load {load}")
print(line)
if "-rk4" in variant:
    ref_dir = os.path.join(work, variant.split("-rk4")[0] + run)
    if os.path.exists(os.path.join(ref_dir, "summary.json")):
        m = json.load(open(os.path.join(ref_dir, "summary.json")))["modes"]
        k = s["modes"]
        used, worst_f, worst_d, unmatched = set(), 0.0, 0.0, 0
        for a in m:
            scale = max(math.hypot(a["decay_rate_per_s"], 2 * math.pi * a["frequency_hz"]), 1e-9)
            best, bj = None, None
            for j, b in enumerate(k):
                if j in used or b["label"] != a["label"] or b.get("coordinate") != a.get("coordinate") or b["harmonic"] != a["harmonic"]:
                    continue
                d = (abs(a["decay_rate_per_s"] - b["decay_rate_per_s"]) + 2 * math.pi * abs(a["frequency_hz"] - b["frequency_hz"])) / scale
                if best is None or d < best: best, bj = d, j
            if bj is None: unmatched += 1; continue
            used.add(bj)
            b = k[bj]
            worst_f = max(worst_f, 2 * math.pi * abs(a["frequency_hz"] - b["frequency_hz"]) / scale)
            worst_d = max(worst_d, abs(a["decay_rate_per_s"] - b["decay_rate_per_s"]) / scale)
        print(f"  {variant} vs Magnus: {len(m)} modes, largest |d omega| / |eta| {worst_f:.1e}, |d sigma| / |eta| {worst_d:.1e}, "
              f"{unmatched} without a counterpart of the same label / coordinate / harmonic")
PY
  done
done
