#!/usr/bin/env bash
# Forward-flight trim benchmark (issue 6 target: under 15 minutes on 2 cores): `rotor3d trim` of the ING-1-class
# Mars blade (examples/mars_blade/forward_flight.toml, 32k free DOFs, mu = 0.09, lift and zero hub moments) with
# the variant's [trim]/[transient] keys; wall time and peak memory by /usr/bin/time -v, and from summary.json the
# trim iterations, revolutions, controls, residual and the last revolution's periodic change.
# Usage: [ROTOR3D_BIN=path/to/rotor3d] scripts/bench_trim.sh [variant]
#   variant: rigid (default: jacobian = start = "rigid_blade", delayed feedback), slow (the same with the slow-mode
#   extrapolation instead of the delayed feedback), fd (the example as it is), freewake (rigid, with [flight] inflow =
#   "free_wake" and a 2 + 1 turn wake at the 7.5 deg step: the issue's free-wake trim)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
variant="${1:-rigid}"
bin="${ROTOR3D_BIN:-$here/build/rotor3d}"
work="$(mktemp -d)"
case_file="$here/examples/mars_blade/.bench_trim.toml"
trap 'rm -rf "$work" "$case_file"' EXIT
cp "$here/examples/mars_blade/forward_flight.toml" "$case_file"
if [[ "$variant" == rigid || "$variant" == slow || "$variant" == freewake ]]; then
  sed -i 's/^max_revolutions = .*/max_revolutions = 4\njacobian = "rigid_blade"\nstart = "rigid_blade"/' "$case_file"
  solver=delayed_feedback; [[ "$variant" == slow ]] && solver=slow_modes
  sed -i "s/^revolutions = 4$/revolutions = 4\nperiodic_solver = \"$solver\"/" "$case_file"
fi
if [[ "$variant" == freewake ]]; then
  sed -i 's/^inflow = "drees"/inflow = "free_wake"/' "$case_file"
  printf '\n[wake]\nturns = 2.0\nfar_wake_turns = 1.0\n' >> "$case_file"
fi
# Passive OpenMP waiting: on a shared machine spinning threads starve each other (tests/cli_run.hpp).
OMP_WAIT_POLICY=passive /usr/bin/time -v "$bin" trim "$case_file" --threads 2 --out "$work/trim" 2> "$work/time.txt" | \
  grep -E "^trim|rev +[0-9]+:" || true
python3 - "$work/trim/summary.json" "$work/time.txt" <<'PY'
import json, re, sys
s = json.load(open(sys.argv[1])); t = open(sys.argv[2]).read()
wall = re.search(r"Elapsed \(wall clock\) time.*: (.*)", t).group(1)
cpu = float(re.search(r"User time \(seconds\): ([\d.]+)", t).group(1)) + float(re.search(r"System time \(seconds\): ([\d.]+)", t).group(1))
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) / 1024
tr = s["trim"]
print(f"converged {tr['converged']}, iterations {tr['iterations']}, revolutions {s['revolutions']}, controls {tr['controls_deg']}, "
      f"residual {tr['residual']:.2e}, periodic change {s['periodic_change']:.2e}, wall {wall}, CPU {cpu:.0f} s, peak {rss:.0f} MiB")
PY
