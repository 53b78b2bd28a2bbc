#!/usr/bin/env bash
# A stand-in for run_trial in the tests of apps/run_experiments: prints (and with --report writes) a canned
# report at once, and appends its command line to $FAKE_RUN_TRIAL_LOG (one line per invocation).
#   success: seed mod 3 != 0; otherwise failure_reason "body_contact:LF_SHANK" (scenario *_up*) or "stuck"
#   distance_m = seed / 2, duration_s = 3, mean_velocity_mps = 0.25 (successes) else null
# Faults by seed: $FAKE_RUN_TRIAL_CRASH_SEED killed by SIGSEGV, $FAKE_RUN_TRIAL_FAIL_SEED exit status 4
# without a report, $FAKE_RUN_TRIAL_HANG_SEED sleeps 1000 s. $FAKE_RUN_TRIAL_SLEEP: seconds before the report.
set -u
scenario="" controller="perceptive" impedance="on" seed=0 report="" plot="" offset=""
args="$*"
while [ $# -gt 0 ]; do
  case "$1" in
    --scenario) scenario="$2"; shift 2 ;;
    --controller) controller="$2"; shift 2 ;;
    --impedance) impedance="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --report) report="$2"; shift 2 ;;
    --plot) plot="$2"; shift 2 ;;
    --start-offset) offset="$2"; shift 2 ;;
    *) shift ;;
  esac
done
[ -n "${FAKE_RUN_TRIAL_LOG:-}" ] && echo "$args" >> "$FAKE_RUN_TRIAL_LOG"
sleep "${FAKE_RUN_TRIAL_SLEEP:-0}"
[ "$seed" = "${FAKE_RUN_TRIAL_CRASH_SEED:-none}" ] && kill -SEGV $$
[ "$seed" = "${FAKE_RUN_TRIAL_FAIL_SEED:-none}" ] && { echo "fake run_trial: failing" >&2; exit 4; }
[ "$seed" = "${FAKE_RUN_TRIAL_HANG_SEED:-none}" ] && exec sleep 1000
if [ $((seed % 3)) -ne 0 ]; then
  success=true; reason=""; outcome=goal; velocity=0.25
else
  success=false; velocity=null
  case "$scenario" in *_up*) reason="body_contact:LF_SHANK"; outcome=fall ;; *) reason="stuck"; outcome=stuck ;; esac
fi
distance=$(awk "BEGIN { print $seed / 2 }")
plot_json=null
if [ -n "$plot" ]; then
  printf 'fake plot of %s seed %s\n' "$scenario" "$seed" > "$plot"
  plot_json="{\"path\": \"$plot\", \"error\": null}"
fi
text=$(cat <<JSON
{
  "success": $success,
  "failure_reason": "$reason",
  "outcome": "$outcome",
  "distance_m": $distance,
  "duration_s": 3,
  "mean_velocity_mps": $velocity,
  "controller": "$controller",
  "impedance": "$impedance",
  "scenario": "$scenario",
  "seed": $seed,
  "start_offset": [${offset:-0,0,0}],
  "wall_time_s": 1.5,
  "sim_exit": "exit status 0",
  "plot": $plot_json,
  "sim": {"final_base": [$distance, 0, 0.54], "ticks": 1200}
}
JSON
)
echo "$text"
[ -n "$report" ] && echo "$text" > "$report"
exit 0
