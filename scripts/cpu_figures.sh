#!/usr/bin/env bash
# Remakes every figure folder a CPU can make, on the default robot unless the folder compares robots
# (figures/README.md lists them, the GPU ones and each folder's command). Every folder records the
# command, commit, device, date and wall time that made it (provenance.json).
# Usage: bash scripts/cpu_figures.sh [NAME ...]   (default: all but calibration, scorer, calibration16 and profiles; about 3 hours on 2 cores)
# Names: quick robots rabbit biped7 walk response ground_courses ground_sweep hw study fig3_paper kappa_ref sensitivity
#        limit_cycle bench calibration scorer calibration16 profiles
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
sweep_folder() {  # DIR: keep results.csv gzipped, drop the part files
  gzip -f "$1/results.csv"
  rm -rf "$1/chunks"
}
keep_study() {  # SRC DIR: a study folder's files worth keeping (rows, findings, figures, the pushes' summary)
  cp "$1"/study.csv "$1"/study.json "$1"/*.png "$1"/*.pdf "$1"/provenance.json "$2/"
  cp "$1/pushes/summary.json" "$2/pushes_summary.json"
  cp "$1/pushes/tolerance.csv" "$2/pushes_tolerance.csv"
}
fig3_folder() {  # CONFIG DIR [ARGS]: a Fig. 3 sweep, its figures, its files kept
  local config=$1 d=$2
  shift 2
  rm -rf "$d"
  mjxwalk sweep run "$config" --out "$d" --quiet "$@"
  mjxwalk figure fig3 "$d" && mjxwalk figure map "$d"
  sweep_folder "$d"
}
quick() { fig3_folder sweeps/quick.toml figures/quick; }
robots() { fig3_folder sweeps/quick.toml figures/quick_nominal --model nominal; }  # the first-guess robot, beside the default
rabbit() {  # the second robot (robots/rabbit/card.toml): its demonstration, its walk, its quick Fig. 3, its return map
  mjxwalk robot demo --robot robots/rabbit/card.toml --out-dir robots/rabbit  # deterministic: the committed CSV again
  rm -rf figures/walk_rabbit && mkdir -p figures/walk_rabbit
  mjxwalk walk --robot robots/rabbit/card.toml --seconds 30 --out figures/walk_rabbit/reset --json figures/walk_rabbit/reset.json
  mjxwalk walk --robot robots/rabbit/card.toml --seconds 30 --no-reset --out figures/walk_rabbit/no_reset \
    --json figures/walk_rabbit/no_reset.json
  rm -rf figures/gait_rabbit
  mjxwalk robot gait --robot robots/rabbit/card.toml --scan --out figures/gait_rabbit  # the omega0 x alpha scan, every setting
  fig3_folder sweeps/quick_rabbit.toml figures/quick_rabbit --robot robots/rabbit/card.toml
  rm -rf figures/stability_rabbit
  mjxwalk cycle stability --robot robots/rabbit/card.toml --decay-forces 36,-12 --out figures/stability_rabbit  # 12x: its mass
}
fig3_paper() { fig3_folder sweeps/fig3_paper_cpu.toml figures/fig3_paper_cpu; }  # the paper's resolution (about 20 min)
walk() {
  rm -rf figures/walk && mkdir -p figures/walk
  mjxwalk walk --seconds 30 --out figures/walk/reset --json figures/walk/reset.json --gif figures/walk/walk.gif
  mjxwalk walk --seconds 30 --no-reset --out figures/walk/no_reset --json figures/walk/no_reset.json
  mjxwalk walk --seconds 30 --reset-off-at 10 --out figures/walk/reset_off_10s --json figures/walk/reset_off_10s.json
}
response() {  # the paper's Figs. 4 and 5: +6 N at 0.5 rad, -2 N at 2.0 rad, with and without reset
  rm -rf figures/response
  mjxwalk push --force 6 --phase 0.5 --out figures/response/fig4_forward_6N.png --json figures/response/fig4.json
  mjxwalk push --force -2 --phase 2.0 --out figures/response/fig5_backward_2N.png --json figures/response/fig5.json
}
ground_courses() {  # the see-saw (paper Figs. 8-11) and friction patches; the see-saw on the nominal robot too
  for g in seesaw patches; do
    rm -rf "figures/$g"
    mjxwalk walk --ground "$g" --both --seconds 20 --out "figures/$g" --json "figures/$g/walk.json"
  done
  rm -rf figures/seesaw_nominal
  mjxwalk walk --model nominal --ground seesaw --both --seconds 20 --out figures/seesaw_nominal \
    --json figures/seesaw_nominal/walk.json
}
ground_sweep() {
  rm -rf figures/ground
  mjxwalk sweep ground --samples 64 --seconds 12 --out figures/ground
}
hw() {
  rm -rf figures/hw && mkdir -p figures/hw
  # A fall or a missed deadline is a result to record, not an error of the script: `|| true`.
  mjxwalk hw run --backend idle --seconds 20 --json figures/hw/idle_20s.json || true
  mjxwalk hw run --backend mujoco --seconds 20 --json figures/hw/mujoco_20s.json --log "$tmp/hw.npz" || true
  mjxwalk figure hwlog "$tmp/hw.npz" --out figures/hw/mujoco_20s.png
  mjxwalk hw sim --port 47011 --seconds 25 & sim=$!
  sleep 2
  mjxwalk hw run --backend udp --port 47011 --seconds 20 --json figures/hw/udp_20s.json || true
  wait "$sim" || true
}
study() {  # the quick K0 x alpha study with reset, and its no-reset column
  local s dest
  for s in k0_alpha_quick k0_quick_no_reset; do
    dest=figures/study_quick
    [ "$s" = k0_quick_no_reset ] && dest=figures/study_quick_no_reset
    rm -rf "$tmp/$s"
    mjxwalk sweep study "sweeps/$s.toml" --out "$tmp/$s" --quiet
    rm -rf "$dest" && mkdir -p "$dest"
    keep_study "$tmp/$s" "$dest"
  done
}
sweep_set() {  # DIR AXIS=V1,V2...: sweeps/sensitivity.toml at the robot's own values (centre/) and one axis at a time
  local d=$1 axis
  shift
  rm -rf "$d" && mkdir -p "$d"
  mjxwalk sweep run sweeps/sensitivity.toml --out "$d/centre" --quiet >/dev/null
  sweep_folder "$d/centre"
  for axis in "$@"; do
    mjxwalk sweep run sweeps/sensitivity.toml --axis "$axis" --out "$d/${axis%%=*}" --quiet >/dev/null
    sweep_folder "$d/${axis%%=*}"
  done
  mjxwalk figure means $(ls -d "$d"/*/ | grep -v /centre/) --centre "$d/centre" --out "$d/means.png"
}
kappa_ref() {  # the search's own kappa_ref (12.56) beside 14 and the shipped 16 (10 min)
  rm -rf figures/kappa_ref_fitted
  mjxwalk sweep run sweeps/sensitivity.toml --axis kappa_ref=12.5563,14,16 --out figures/kappa_ref_fitted --quiet >/dev/null
  mjxwalk figure means figures/kappa_ref_fitted && sweep_folder figures/kappa_ref_fitted
}
sensitivity() {  # one value at a time around the default robot, about 10 % each way (40 min)
  sweep_set figures/sensitivity_fitted K0=0.481,0.588 knee_kp=17.6,21.6 hip_kp=15.3,18.7 torso_iyy=0.0072,0.0088 \
    sole_radius=0.0397,0.0485 push_z=0.287,0.350 torso_com_z=-0.126,-0.103
}
limit_cycle() {  # after study: the radius map reads figures/study_quick (about 90 min)
  rm -rf figures/stability figures/reset_design figures/stability_map figures/gsn_map
  bash scripts/stability_figures.sh figures cpu
}
bench() {
  mkdir -p figures/bench
  mjxwalk bench kernel --batches 128,512 --json figures/bench/cpu_2core.json --plot figures/bench/cpu_2core.png
}
calibration() {  # the search that found the default robot, run again by today's code (35 min)
  # The record of the search that found it, and the command that writes the robot from it, are in
  # robots/biped5/fitted_search/ (made once, kept as made): a rerun may find another best, and the
  # robot changes only by a deliberate `mjxwalk robot model --search DIR --out mjxwalk/assets/biped_fitted.xml`.
  local d=figures/calibration_k0_rerun
  rm -rf "$d"
  mjxwalk calibrate run sweeps/calibrate_k0_cpu.toml --out "$d" --rescore 2 --no-sensitivity --quiet
}
biped7() {  # a leg of three joints (robots/biped7/card.toml): its demonstration, gait check, walk and quick Fig. 3
  mjxwalk robot demo --robot robots/biped7/card.toml --out-dir robots/biped7  # deterministic: the committed CSV again
  rm -rf figures/gait_biped7
  mjxwalk robot gait --robot robots/biped7/card.toml --out figures/gait_biped7
  rm -rf figures/walk_biped7 && mkdir -p figures/walk_biped7
  mjxwalk walk --robot robots/biped7/card.toml --seconds 30 --out figures/walk_biped7/reset --json figures/walk_biped7/reset.json
  mjxwalk walk --robot robots/biped7/card.toml --seconds 30 --no-reset --out figures/walk_biped7/no_reset \
    --json figures/walk_biped7/no_reset.json
  fig3_folder sweeps/quick.toml figures/quick_biped7 --robot robots/biped7/card.toml
}
scorer() {  # the scorers side by side on 8 candidates (27 min), on a search's own generations (15 min), relayed (15 min)
  mjxwalk calibrate scorers sweeps/calibrate_k0.toml --out figures/calibration_scorer_warm --candidates 8 --repeat 2 \
    --scorers grid,bisect,bisect-warm
  mjxwalk calibrate scorers sweeps/calibrate16_cpu.toml --from-search figures/calibration_16axes --generations 3 \
    --out figures/calibration_scorer_replay
  mjxwalk calibrate scorers sweeps/calibrate_k0.toml --out figures/calibration_scorer_relay --candidates 8 --repeat 1 \
    --scorers grid,bisect-warm,bisect-relay --oracle
}
calibration16() {  # the 16-axis search from the default robot at CPU size (bisect scorer, 20 min), its slices (12 min)
  local d=figures/calibration_16axes
  rm -rf "$d"
  mjxwalk calibrate run sweeps/calibrate16_cpu.toml --out "$d" --no-sensitivity --slices 6 --quiet
}
profiles() {  # the calibration loss's profiles along 4 axes around the default robot (3 values, a 4 x 1 search each)
  local d=figures/calibration_profiles
  rm -rf "$d"
  mjxwalk calibrate profile sweeps/calibrate16_cpu.toml --out "$d" --axes K0,hip_kp,sole_radius,torso_com_z --values 3 \
    --population 4 --generations 1 --quiet
}
for job in "${@:-quick robots rabbit biped7 walk response ground_courses ground_sweep hw study fig3_paper kappa_ref sensitivity limit_cycle bench}"; do
  for j in $job; do echo "== $j"; ( time "$j" ) 2>&1 | tail -3; done
done
