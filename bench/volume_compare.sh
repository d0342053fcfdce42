#!/usr/bin/env bash
# deflect's volume frames beside VTK's vtkFixedPointVolumeRayCastMapper
# (bench/volume_vtk.py), in one run, for docs/performance.md: the MRI head of
# examples/mri_head.json at 512x512, shaded dvr, half-voxel steps, all cores.
#
#   bench/volume_compare.sh BUILD_DIR [ROUNDS]
#
# Each round runs deflect_bench's three volume benchmarks, then VTK's script,
# so both sides see the same machine load; the figures are medians over the
# rounds of each round's figure (deflect: the fastest of its 3 repetitions;
# VTK: the fastest of 5 steady frames), wall clock and process CPU time.
# VTK needs python3-vtk9, xvfb and xauth (apt-get install python3-vtk9 xvfb xauth).
# BASE_BENCH=/path/to/an/older/deflect_bench adds its volume frames to each
# round too ("base ..."), for before/after figures under the same load.
set -euo pipefail
build=${1:?usage: volume_compare.sh BUILD_DIR [ROUNDS]}
rounds=${2:-3}
here=$(cd "$(dirname "$0")" && pwd)
python=${PYTHON:-/usr/bin/python3}  # Debian's python, where python3-vtk9 installs
work=$(mktemp -d /tmp/volume_compare.XXXXXX)

echo "== machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq "$rounds"); do
  "$build/bench/deflect_bench" --benchmark_filter='Volume' --benchmark_format=json 2>/dev/null >"$work/deflect_$r.json"
  if [ -n "${BASE_BENCH:-}" ]; then
    "$BASE_BENCH" --benchmark_filter='Volume' --benchmark_format=json 2>/dev/null >"$work/base_$r.json"
  fi
  xvfb-run -a -s "-screen 0 1024x768x24" "$python" "$here/volume_vtk.py" 6 >"$work/vtk_$r.txt" 2>/dev/null
  echo "   round $r done, load $(cut -d' ' -f1-3 /proc/loadavg)"
done
"$python" - "$work" "$rounds" <<'EOF'
import json, re, statistics, sys
work, rounds = sys.argv[1], int(sys.argv[2])
rows = {}  # name -> list of (wall ms, cpu ms), one per round
for r in range(1, rounds + 1):
    for b in json.load(open(f"{work}/deflect_{r}.json"))["benchmarks"]:
        if b.get("aggregate_name") == "min":
            name = b["run_name"].split("/")[0].replace("BM_VolumeHead", "deflect ")
            rows.setdefault(name, []).append((b["real_time"], b["cpu_time"]))
    try:
        for b in json.load(open(f"{work}/base_{r}.json"))["benchmarks"]:
            if b.get("aggregate_name") == "min":
                name = b["run_name"].split("/")[0].replace("BM_VolumeHead", "base ")
                rows.setdefault(name, []).append((b["real_time"], b["cpu_time"]))
    except FileNotFoundError:
        pass
    text = open(f"{work}/vtk_{r}.txt").read()
    m = re.search(r"best of the next \d+: ([\d.]+) ms .*all threads: ([\d.]+) ms", text)
    rows.setdefault("VTK steady", []).append((float(m.group(1)), float(m.group(2))))
    m = re.search(r"first frame ([\d.]+) ms", text)
    rows.setdefault("VTK first frame", []).append((float(m.group(1)), float("nan")))
med = {k: (statistics.median(w for w, _ in v), statistics.median(c for _, c in v)) for k, v in rows.items()}
print(f"{'frame':32s} {'wall ms':>9s} {'cpu ms':>9s}   rounds (wall/cpu)")
for k, v in rows.items():
    print(f"{k:32s} {med[k][0]:9.1f} {med[k][1]:9.1f}   " + ", ".join(f"{w:.0f}/{c:.0f}" for w, c in v))
def ratio(a, b, i):
    return med[a][i] / med[b][i]
vtk = "VTK steady"
for a, b in (("deflect Deflected", vtk), ("deflect Undeflected", vtk), ("deflect Deflected", "deflect Undeflected"),
             ("deflect ResampleThenRender", "deflect Deflected"), ("base Deflected", vtk),
             ("base Deflected", "deflect Deflected"), ("base Undeflected", "deflect Undeflected")):
    if a not in med or b not in med:
        continue
    print(f"{a} / {b}: wall {ratio(a, b, 0):.2f}, cpu {ratio(a, b, 1):.2f}")
# Per round, side by side: the ratio that matters, taken within each round.
def per_round(a, b, label):
    if a not in rows or b not in rows:
        return
    per = [rows[a][r][0] / rows[b][r][0] for r in range(rounds)]
    print(f"{label} per round, wall: " + ", ".join(f"{x:.2f}" for x in per) + f"  (median {statistics.median(per):.2f})")
per_round("deflect Deflected", vtk, "deflected / VTK")
# Before / after under the same load: the medians of the columns above mix rounds.
per_round("base Deflected", "deflect Deflected", "base / this build, deflected,")
per_round("base Undeflected", "deflect Undeflected", "base / this build, undeflected,")
EOF
