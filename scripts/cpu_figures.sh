#!/usr/bin/env bash
# Regenerates every figure folder that a CPU can make (figures/README.md lists them and the GPU
# ones). Usage: bash scripts/cpu_figures.sh [NAME ...]   (default: all; about 7.5 hours on 2 cores)
# Names: quick walk response ground_courses ground_sweep hw study limit_cycle calibration calibration_probe
#        calibration_sensitivity study_full_calibrated fitted study_fitted fitted_sensitivity study_full_fitted bench
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
sweep_folder() {  # DIR: keep results.csv gzipped, drop the part files
  gzip -f "$1/results.csv"
  rm -rf "$1/chunks"
}
keep_study() {  # SRC DIR: a study folder's files worth keeping (rows, findings, figures, the pushes' summary)
  cp "$1"/study.csv "$1"/study.json "$1"/*.png "$1"/*.pdf "$2/"
  cp "$1/pushes/summary.json" "$2/pushes_summary.json"
  cp "$1/pushes/tolerance.csv" "$2/pushes_tolerance.csv"
}
quick() {
  rm -rf figures/quick
  mjxwalk sweep sweeps/quick.toml --out figures/quick --quiet
  mjxwalk figure fig3 figures/quick && mjxwalk figure map figures/quick
  sweep_folder figures/quick
}
walk() {
  rm -rf figures/walk && mkdir -p figures/walk
  mjxwalk walk --seconds 30 --out figures/walk/reset --json figures/walk/reset.json --gif figures/walk/walk.gif
  mjxwalk walk --seconds 30 --no-reset --out figures/walk/no_reset --json figures/walk/no_reset.json
  mjxwalk walk --seconds 30 --reset-off-at 10 --out figures/walk/reset_off_10s --json figures/walk/reset_off_10s.json
}
response() {
  rm -rf figures/response
  mjxwalk response --force 12 --phase 1.5 --out figures/response/forward_12N.png
  mjxwalk response --force -6 --phase 2.5 --out figures/response/backward_6N.png
}
ground_courses() {
  for g in seesaw patches; do
    rm -rf "figures/$g"
    mjxwalk walk --ground "$g" --both --seconds 20 --out "figures/$g" --json "figures/$g/walk.json"
  done
}
ground_sweep() {
  rm -rf figures/ground
  mjxwalk ground-sweep --samples 64 --seconds 12 --out figures/ground
}
hw() {
  rm -rf figures/hw && mkdir -p figures/hw
  # A fall or a missed deadline is a result to record, not an error of the script: `|| true`.
  mjxwalk hw --backend idle --seconds 20 --json figures/hw/idle_20s.json || true
  mjxwalk hw --backend mujoco --seconds 20 --json figures/hw/mujoco_20s.json --log "$tmp/hw.npz" || true
  mjxwalk figure hwlog "$tmp/hw.npz" --out figures/hw/mujoco_20s.png
  mjxwalk robot-sim --port 47011 --seconds 25 & sim=$!
  sleep 2
  mjxwalk hw --backend udp --port 47011 --seconds 20 --json figures/hw/udp_20s.json || true
  wait "$sim" || true
}
study() {
  for s in k0_alpha_quick k0_quick_no_reset; do
    dest=figures/study_${s#k0_}
    [ "$s" = k0_alpha_quick ] && dest=figures/study_quick
    [ "$s" = k0_quick_no_reset ] && dest=figures/study_quick_no_reset
    mjxwalk study "sweeps/$s.toml" --out "$tmp/$s" --quiet
    rm -rf "$dest" && mkdir -p "$dest"
    keep_study "$tmp/$s" "$dest"
  done
}
bench() {
  mjxwalk bench --batches 128,512 --json figures/bench/cpu_2core.json --plot figures/bench/cpu_2core.png
}
robot_figures() {  # MODEL CONFIG: its Fig. 3 (figures/fig3_MODEL), the paper's showcase pushes and a walk (response_MODEL)
  local m=$1
  mjxwalk sweep "$2" --model "$m" --out "figures/fig3_$m" --quiet
  mjxwalk figure fig3 "figures/fig3_$m" && mjxwalk figure map "figures/fig3_$m"
  sweep_folder "figures/fig3_$m"
  mjxwalk response --model "$m" --force 6 --phase 0.5 --out "figures/response_$m/fig4_forward_6N.png"
  mjxwalk response --model "$m" --force -2 --phase 2.0 --out "figures/response_$m/fig5_backward_2N.png"
  mjxwalk walk --model "$m" --both --seconds 20 --json "figures/response_$m/walk.json"
}
calibration() {  # the second stage's robot shipped (about 15 min): its Fig. 3, showcases and study
  # figures/calibration and figures/calibration_refine (the first two stages) were scored by earlier
  # versions of the loss (docs/calibration.md) and are kept as made
  rm -rf figures/fig3_calibrated figures/study_calibrated figures/response_calibrated
  cp figures/calibration_refine/biped_calibrated.xml mjxwalk/assets/biped_calibrated.xml
  robot_figures calibrated sweeps/fig3_cpu.toml
  robot_study calibrated
}
robot_study() {  # MODEL: the quick K0 x alpha study (sweeps/k0_alpha_calibrated_quick.toml) on MODEL (10 min)
  local d=figures/study_$1
  rm -rf "$d" && mkdir -p "$d"
  mjxwalk study sweeps/k0_alpha_calibrated_quick.toml --model "$1" --out "$tmp/study_$1" --quiet
  keep_study "$tmp/study_$1" "$d"
}
calibration_probe() {  # the third stage (45 min), the search with kappa_ref (20 min), neither robot shipped; the kappa_ref sweep (10 min)
  rm -rf figures/calibration_polish figures/calibration_kappa figures/kappa_ref_calibrated
  mjxwalk calibrate sweeps/calibrate_polish.toml --out figures/calibration_polish --no-sensitivity --quiet
  mjxwalk calibrate sweeps/calibrate_kappa.toml --out figures/calibration_kappa --no-sensitivity --quiet
  mjxwalk sweep sweeps/kappa_ref_calibrated.toml --out figures/kappa_ref_calibrated --quiet
  mjxwalk figure means figures/kappa_ref_calibrated
  sweep_folder figures/kappa_ref_calibrated
}
study_full() {  # MODEL: sweeps/k0_alpha.toml at its full size on MODEL (192 gaits; about 50 min)
  local d=figures/study_k0_alpha_$1
  mjxwalk study sweeps/k0_alpha.toml --model "$1" --out "$tmp/study_full_$1" --quiet \
    --protocol chunk=128 --protocol tail_chunk=0 --protocol converge_strikes=4
  rm -rf "$d" && mkdir -p "$d"
  keep_study "$tmp/study_full_$1" "$d"
}
study_full_calibrated() { study_full calibrated; }
study_full_fitted() { study_full fitted; }
sensitivity() {  # MODEL DIR AXIS=V1,V2...: one axis at a time around MODEL at Fig. 3's protocol, every 0.5 rad
  local model=$1 d=$2 axis
  shift 2
  rm -rf "$d" && mkdir -p "$d"
  mjxwalk sweep sweeps/sensitivity_calibrated.toml --model "$model" --out "$d/centre" --quiet >/dev/null
  sweep_folder "$d/centre"
  for axis in "$@"; do
    mjxwalk sweep sweeps/sensitivity_calibrated.toml --model "$model" --axis "$axis" --out "$d/${axis%%=*}" --quiet >/dev/null
    sweep_folder "$d/${axis%%=*}"
  done
  mjxwalk figure means $(ls -d "$d"/*/ | grep -v /centre/) --centre "$d/centre" --out "$d/means.png"
}
calibration_sensitivity() {  # one axis at a time around the calibrated robot at Fig. 3's protocol (40 min)
  sensitivity calibrated figures/sensitivity_calibrated torso_com_z=-0.14,-0.09 torso_iyy=0.0075,0.0167 \
    push_z=0.265,0.335 sole_radius=0.0426,0.0526 friction=0.785,1.005 contact_timeconst=0.014,0.0263 \
    contact_dampratio=0.5,2.0 hip_armature=0.0005,0.005 knee_armature=0.001,0.008 joint_damping=0.0,0.05 \
    hip_torque=3.42,4.0 hip_kp=13.6,20.4 knee_kp=15.2,22.8 omega0=4.5,5.0,6.5,7.5 K0=0.2,0.5
  rm -rf figures/k0_kappa_ref_calibrated  # the adaptation gain that lowers the no-reset means, with kappa_ref
  mjxwalk sweep sweeps/sensitivity_calibrated.toml --axis K0=0.5 --axis kappa_ref=7,10,14 \
    --out figures/k0_kappa_ref_calibrated --quiet >/dev/null && sweep_folder figures/k0_kappa_ref_calibrated
}
fitted() {  # the search with K0 and kappa_ref (35 min), the fitted robot, its Fig. 3 at the paper's resolution (40 min)
  local d=figures/calibration_k0
  rm -rf "$d" figures/fig3_fitted figures/kappa_ref_fitted figures/response_fitted
  mjxwalk calibrate sweeps/calibrate_k0_cpu.toml --model calibrated --out "$d" --rescore 2 --no-sensitivity --quiet
  # the best with kappa_ref 16: at 12.56 and 14 the Fig. 5 push fells it with reset at Fig. 3's protocol (kappa_ref_fitted)
  mjxwalk model --search "$d" --set kappa_ref=16 --out mjxwalk/assets/biped_fitted.xml
  mjxwalk sweep sweeps/sensitivity_calibrated.toml --model fitted --axis kappa_ref=12.5563,14,16 \
    --out figures/kappa_ref_fitted --quiet >/dev/null
  mjxwalk figure means figures/kappa_ref_fitted && sweep_folder figures/kappa_ref_fitted
  robot_figures fitted sweeps/fig3_paper_cpu.toml
}
study_fitted() { robot_study fitted; }
fitted_sensitivity() {  # one axis at a time around the fitted robot, 10 % each way (25 min)
  sensitivity fitted figures/sensitivity_fitted K0=0.481,0.588 knee_kp=17.6,21.6 hip_kp=15.3,18.7 \
    torso_iyy=0.0072,0.0088 sole_radius=0.0397,0.0485 push_z=0.287,0.350 torso_com_z=-0.126,-0.103
}
limit_cycle() {  # after study: the radius map reads figures/study_quick
  rm -rf figures/stability figures/reset_design figures/stability_map
  bash scripts/stability_figures.sh figures cpu
}
for job in "${@:-quick walk response ground_courses ground_sweep hw study limit_cycle calibration calibration_probe calibration_sensitivity study_full_calibrated fitted study_fitted fitted_sensitivity study_full_fitted bench}"; do
  for j in $job; do echo "== $j"; ( time "$j" ) 2>&1 | tail -3; done
done
