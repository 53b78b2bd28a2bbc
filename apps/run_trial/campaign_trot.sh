#!/usr/bin/env bash
# The trot campaign (LocomotionController; issue #7's "Done when" trials, re-run for issue #10 with the
# modelled planner latency in lockstep, plus slope and blocks from several start poses), by hand:
#   apps/run_trial/campaign_trot.sh [BUILD_DIR] [DURATION_S]
# BUILD_DIR defaults to build/<anything with run_trial>; DURATION_S (default 60) is the length of the flat
# and real-time trials. Runs every trial through run_trial (its own private network namespace, never the
# host network), sequentially, and prints one table row per trial. Reports land in $OUT (default
# /tmp/campaign_trot). Exit status 0 when every trial met its expectation, 1 otherwise; the last line
# counts them.
# Expectations: walking trials end by time ("timeout") or at the goal; slope/blocks reach the goal; the
# stand and turning-in-place trials make no progress toward a goal by design, so they run with the
# simulator's stuck detection off (--stuck-window 0) and must end by time; real time: no overruns (the
# controller thread pinned to CPU 1; lockstep has no deadline, so its reports carry no overruns).
# EXTRA_ARGS (environment): run_trial arguments added to every trial, e.g. the simulator's more honest
# robot of issue #15: EXTRA_ARGS="--sim-arg --actuator-model --sim-arg on --sim-arg --command-latency --sim-arg 1".
# Names: --controller perceptive|blind is the pipeline, --controller-kind trot|stand the controller. The
# camera is off in the blind trials (the blind trot does not use it); the perceptive ones run the whole
# pipeline (camera, elevation mapper, foothold search; in lockstep the map sync of run_trial). CAMERA=off
# (environment) turns the camera off in the perceptive trials too (the pipeline without a map, as before
# 2026-12-25).
set -u
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
BUILD="${1:-}"
DUR="${2:-60}"
if [[ -z "$BUILD" ]]; then
  for d in "$ROOT"/build/*/; do [[ -x "$d/apps/run_trial/run_trial" ]] && BUILD="$d" && break; done
fi
RUN="$BUILD/apps/run_trial/run_trial"
[[ -x "$RUN" ]] || { echo "no run_trial in '$BUILD'" >&2; exit 2; }
OUT="${OUT:-/tmp/campaign_trot}"
mkdir -p "$OUT"
PUSH_T=$(python3 -c "print(min(20.0, $DUR / 2))")

# name | expected outcomes (comma list) | run_trial arguments
TRIALS=(
  "flat_0.3_blind|timeout,goal|--scenario flat --controller blind --velocity 0.3 --duration $DUR --goal 100,0"
  "flat_0.3_perceptive|timeout,goal|--scenario flat --controller perceptive --velocity 0.3 --duration $DUR --goal 100,0"
  "flat_0.5_blind|timeout,goal|--scenario flat --controller blind --velocity 0.5 --duration $DUR --goal 100,0"
  "flat_0.5_perceptive|timeout,goal|--scenario flat --controller perceptive --velocity 0.5 --duration $DUR --goal 100,0"
  "side_0.2_blind|timeout,goal|--scenario flat --controller blind --velocity 0,0.2 --duration $DUR --goal 0,100"
  "side_0.2_perceptive|timeout,goal|--scenario flat --controller perceptive --velocity 0,0.2 --duration $DUR --goal 0,100"
  "turn_0.5_blind|timeout|--scenario flat --controller blind --velocity 0,0,0.5 --duration $DUR --sim-arg --stuck-window --sim-arg 0"
  "turn_0.5_perceptive|timeout|--scenario flat --controller perceptive --velocity 0,0,0.5 --duration $DUR --sim-arg --stuck-window --sim-arg 0"
  "push_100N_blind|timeout,goal|--scenario flat --controller blind --velocity 0.3 --duration $DUR --goal 100,0 --sim-arg --push --sim-arg $PUSH_T,0.2,0,100,0"
  "push_100N_perceptive|timeout,goal|--scenario flat --controller perceptive --velocity 0.3 --duration $DUR --goal 100,0 --sim-arg --push --sim-arg $PUSH_T,0.2,0,100,0"
  "stand_blind|timeout|--scenario flat --controller blind --velocity 0 --duration $DUR --sim-arg --stuck-window --sim-arg 0"
  "realtime_flat_0.3_perceptive|timeout,goal|--scenario flat --controller perceptive --velocity 0.3 --duration $DUR --goal 100,0 --realtime --controller-arg --cpu --controller-arg 1"
  "realtime_flat_0.3_blind|timeout,goal|--scenario flat --controller blind --velocity 0.3 --duration $DUR --goal 100,0 --realtime --controller-arg --cpu --controller-arg 1"
)

# Slope and blocks from five start poses each (lateral offset y [m], yaw [rad]; the goal keeps the offset),
# both pipelines.
for scene in slope blocks; do
  for pose in "0,0" "-0.5,0" "0.5,0" "0,-0.2" "0,0.2"; do
    IFS=',' read -r y yaw <<< "$pose"
    goal_x=$([[ $scene == slope ]] && echo 6 || echo 5)
    for c in blind perceptive; do
      TRIALS+=("${scene}_y${y}_yaw${yaw}_$c|goal|--scenario $scene --controller $c --velocity 0.3 --goal $goal_x,$y --sim-arg=--start --sim-arg=0,$y,0.56,$yaw")
    done
  done
done

printf "%-30s %-8s %-28s %7s %6s %20s %20s %4s %9s %9s %5s %s\n" trial outcome reason dist_m v_walk "meas vx,vy,wz" "|err| vx,vy,wz" lat p99_us max_us ovr ok
all_ok=0
n_ok=0
n_all=0
for t in "${TRIALS[@]}"; do
  IFS='|' read -r name expect args <<< "$t"
  camera=off
  [[ $args == *"--controller perceptive"* ]] && camera="${CAMERA:-on}"
  # shellcheck disable=SC2086
  "$RUN" --controller-kind trot --sim-arg --camera --sim-arg "$camera" $args ${EXTRA_ARGS:-} --report "$OUT/$name.json" \
    > /dev/null 2> "$OUT/$name.log"
  n_all=$((n_all + 1))
  if python3 - "$OUT/$name.json" "$name" "$expect" <<'PY'; then n_ok=$((n_ok + 1)); else all_ok=1; fi
import json, sys
path, name, expect = sys.argv[1], sys.argv[2], sys.argv[3].split(",")
try:
    r = json.load(open(path))
except Exception as e:
    print(f"{name:<30} no report ({e})"); sys.exit(1)
cs = r.get("controller_stats") or {}; l = cs.get("locomotion") or {}
m = l.get("mean_measured_twist", [0, 0, 0]); e = l.get("mean_abs_twist_error", [0, 0, 0])
tick = r.get("control_tick_us") or {}
realtime = r.get("time_mode") == "realtime"
# Real time: overruns must be 0. Lockstep has no deadline (no overruns): "-" in that column.
ok = r["outcome"] in expect and (not realtime or r.get("overruns") == 0)
ovr = f"{r['overruns']:5d}" if realtime and r.get("overruns") is not None else f"{'-':>5}"
lat = (l.get("plan_latency_ticks") or {}).get("p50")
vw = r.get("mean_velocity_mps")
print(f"{name:<30} {r['outcome']:<8} {r['failure_reason'][:28]:<28} {r['distance_m'] or 0:7.2f} "
      f"{vw if vw is not None else float('nan'):6.3f} "
      f"{m[0]:6.3f},{m[1]:6.3f},{m[2]:6.3f} {e[0]:6.3f},{e[1]:6.3f},{e[2]:6.3f} {lat if lat is not None else '-':>4} "
      f"{tick.get('p99', 0):9.1f} {tick.get('max', 0):9.1f} {ovr} {'yes' if ok else 'NO'}")
sys.exit(0 if ok else 1)
PY
done
echo "$n_ok of $n_all trials met their expectation"
exit $all_ok
