#!/usr/bin/env bash
# Where a trial's wall time goes (issue #14's speed figure): runs one run_trial with each of its processes
# (sim_anymal, perceptive_controller, elevation_mapper) started through a wrapper that measures its CPU
# time (user + sys, bash `times` of the wrapped child), then prints one line: simulated time, wall time,
# real-time factor, CPU seconds of each process, and the figures of the report (map update per cloud,
# control tick). In lockstep the three processes take turns, so wall ≈ the sum of their CPU times plus
# the LCM hand-overs between them (and whatever else the machine runs).
#   apps/run_experiments/profile_trial.sh [--build DIR] RUN_TRIAL_ARGS...
#   apps/run_experiments/profile_trial.sh --scenario step_down --seed 1
# Needs python3 for the report. Exit status: run_trial's.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
BUILD="$ROOT/build/release"
if [[ "${1:-}" == "--build" ]]; then BUILD="$2"; shift 2; fi
APPS="$BUILD/apps"
[[ -x "$APPS/run_trial/run_trial" ]] || { echo "profile_trial.sh: no run_trial in $APPS" >&2; exit 2; }
TMP="$(mktemp -d /tmp/profile_trial.XXXXXX)"
trap 'rm -rf "$TMP"' EXIT

# wrap NAME EXE: $TMP/NAME runs EXE with its arguments, forwards SIGINT/SIGTERM, and writes the child's
# CPU seconds (user sys) to $TMP/NAME.cpu when it ends.
wrap() {
  cat > "$TMP/$1" <<EOF
#!/usr/bin/env bash
"$2" "\$@" &
child=\$!
trap 'kill -INT \$child 2>/dev/null' INT TERM
rc=0
while kill -0 \$child 2>/dev/null; do wait \$child; rc=\$?; done
times > "$TMP/$1.cpu"  # line 2: the children (not in a pipeline: a subshell has none)
exit \$rc
EOF
  chmod +x "$TMP/$1"
}
wrap sim "$APPS/sim_anymal/sim_anymal"
wrap controller "$APPS/perceptive_controller/perceptive_controller"
wrap mapper "$APPS/elevation_mapper/elevation_mapper"

rc=0
"$APPS/run_trial/run_trial" --sim-exe "$TMP/sim" --controller-exe "$TMP/controller" --mapper-exe "$TMP/mapper" \
  --report "$TMP/report.json" "$@" > /dev/null 2> "$TMP/stderr.txt" || rc=$?
if [[ ! -f "$TMP/report.json" ]]; then
  cat "$TMP/stderr.txt" >&2
  exit "$rc"
fi
python3 - "$TMP" <<'EOF'
import json, os, re, sys
tmp = sys.argv[1]
r = json.load(open(os.path.join(tmp, "report.json")))
def cpu(name):
    p = os.path.join(tmp, name + ".cpu")
    if not os.path.exists(p):
        return None
    s = 0.0
    lines = open(p).read().splitlines()
    for m in re.finditer(r"(\d+)m([\d.]+)s", lines[1] if len(lines) > 1 else ""):
        s += 60 * int(m.group(1)) + float(m.group(2))
    return s
wall, sim_s = r["wall_time_s"], r["duration_s"] or 0.0
c = {n: cpu(n) for n in ("sim", "controller", "mapper")}
tick = (r.get("control_tick_us") or {}).get("p50")
upd = r.get("map_update_ms") or {}
cyc = ((r.get("mapper") or {}).get("map_cycle_ms") or {})
fmt = lambda x: "-" if x is None else "%.2f" % x
print("%s %s seed %s: %s, %.2f s simulated in %.2f s wall (%.2fx real time); CPU s: sim %s, controller %s, "
      "mapper %s (sum %s); control tick p50 %s us over %s ticks; map update p50 %s ms, cycle p50 %s ms, %s clouds"
      % (r["scenario"], r["controller"], r["seed"], r["failure_reason"] or "goal", sim_s, wall, sim_s / wall,
         fmt(c["sim"]), fmt(c["controller"]), fmt(c["mapper"]),
         fmt(sum(v for v in c.values() if v is not None)), tick, (r.get("controller_stats") or {}).get("ticks"),
         upd.get("p50"), cyc.get("p50"), (r.get("clouds") or {}).get("published")))
EOF
exit "$rc"
