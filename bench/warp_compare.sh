#!/usr/bin/env bash
# deflect warp beside the usual OpenCV pipeline (bench/warp_opencv.py), in one
# run, for docs/performance.md: a 4096x4096 8-bit RGBA picture through the 16
# deflectors of examples/warp/bench16.json.
#
#   bench/warp_compare.sh BUILD_DIR [ROUNDS]
#
# 1. the warp in memory: deflect_bench's BM_WarpFreshOutput (T_all per pixel and
#    bilinear resampling into a new image) against cv2.remap alone with its map
#    already built (warp_opencv.py stages), on all cores (wall time) and on one
#    thread (CPU time, what other jobs disturb least), alternating ROUNDS times
#    so both see the same machine load; medians;
# 2. whole processes, PNG in and PNG out, with hyperfine (also alternating);
# 3. how far the two outputs differ.
set -euo pipefail
build=${1:?usage: warp_compare.sh BUILD_DIR [ROUNDS]}
rounds=${2:-3}
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
python=${PYTHON:-/usr/bin/python3}  # the system python has python3-opencv
scene="$root/examples/warp/bench16.json"
work=${WORK:-$(mktemp -d /tmp/warp_compare.XXXXXX)}
input="$work/in.png"
[ -f "$input" ] || "$python" "$here/warp_opencv.py" make-input "$input"

echo "== machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== 1. the warp in memory (ms, medians over $rounds rounds)"
: >"$work/warp_ms.txt"
: >"$work/remap_ms.txt"
for _ in $(seq "$rounds"); do
  # Lines "all-cores-wall-ms one-thread-cpu-ms" for each side.
  "$build/bench/deflect_bench" --benchmark_filter='BM_WarpFreshOutput' --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_format=json 2>/dev/null |
    "$python" -c 'import json,sys; r=[b for b in json.load(sys.stdin)["benchmarks"] if b.get("aggregate_name")=="median"]; print(r[0]["real_time"], r[1]["cpu_time"])' \
      >>"$work/warp_ms.txt"
  "$python" "$here/warp_opencv.py" stages "$input" "$scene" --runs 5 --output "$work/stages.png" | tee "$work/stages.txt" |
    awk '/cv2.remap  / {a=$2} /cv2.remap 1 thread/ {b=$5} END {print a, b}' >>"$work/remap_ms.txt"
done
cat "$work/stages.txt"
"$python" - "$work/warp_ms.txt" "$work/remap_ms.txt" <<'EOF'
import statistics, sys
warp = [[float(v) for v in x.split()] for x in open(sys.argv[1])]
remap = [[float(v) for v in x.split()] for x in open(sys.argv[2])]
for i, what in ((0, "all cores, wall"), (1, "one thread, CPU")):
    w = statistics.median(x[i] for x in warp)
    r = statistics.median(x[i] for x in remap)
    print(f"  {what}: deflect warp (T_all + bilinear, new image) {w:6.1f} ms, cv2.remap alone (map prebuilt) "
          f"{r:6.1f} ms, ratio {w / r:.2f}   [rounds: {', '.join(f'{x[i]:.1f}' for x in warp)} | "
          f"{', '.join(f'{x[i]:.1f}' for x in remap)}]")
EOF

echo "== 2. whole processes (PNG in, PNG out)"
hyperfine --warmup 1 --runs $((rounds * 3)) --export-json "$work/hyperfine.json" \
  -n "deflect warp" "$build/deflect warp $input -o $work/deflect.png --scene $scene -q" \
  -n "opencv pipeline" "$python $here/warp_opencv.py warp $input $scene $work/opencv.png"
"$python" - "$work/hyperfine.json" <<'EOF'
import json, sys
r = {x["command"]: x for x in json.load(open(sys.argv[1]))["results"]}
d, o = r["deflect warp"]["median"], r["opencv pipeline"]["median"]
print(f"  medians: deflect {d:.3f} s, opencv {o:.3f} s, ratio {d / o:.2f}")
EOF

echo "== 3. outputs"
ls -l "$work/deflect.png" "$work/opencv.png" | awk '{print "  " $5 " bytes  " $9}'
"$python" "$here/warp_opencv.py" compare "$work/deflect.png" "$work/opencv.png" | sed 's/^/  /'
echo "(files in $work)"
