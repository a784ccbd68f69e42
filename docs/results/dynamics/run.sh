#!/bin/bash
# Training the smoothing stage for an unknown grasp friction and object mass (2026-12-21, eighteenth session):
# what produced the records here. Run from the repository root. The evaluations of the new stages ran on the
# training folders (not shipped: see recommended_dynamics.yaml).
set -eu
R='--env PandaGraspAnyObject --env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02 --episodes 200 --seed 424242 --workers 1'
# the cell whose friction and mass are unknown: both drawn per episode over the training ranges
DYN='--env-option grasp_friction_range=[0.1,1.0] --env-option object_mass_range=[0.5,4.0]'
ev() { out=$1; pol=$2; shift 2; python -m rs_panda_grasp.evaluate $pol $R "$@" --json $out.json > $out.txt; }
D=docs/results/dynamics
# the smoothing stages' teacher in the unknown cell, and three variants of it (teacher_sweep/)
T="teacher:limit_push=2.0,descend_funnel=4.0,lift_to=0.4,approach_height=0.03,descend_cone=0.6,max_speed=0.25,brake_deceleration=2.0,joint_acceleration_limit=4.0,upper_arm_roll_weight=0.1,forearm_roll_weight=0.2,shoulder_lift=true,funnel_ceiling=0.04"
ev $D/teacher_dyn "$T,lift_speed=0.2" $DYN
for v in "lift_speed=0.1" "lift_speed=0.2,grasp_depth=-0.02" "lift_speed=0.2,close_steps=80"; do ev "$D/teacher_sweep/$v" "$T,$v" $DYN; done
# the shipped and the friction-trained stages in the unknown cell
ev $D/shipped_s0_dyn runs/recommended/smoothing $DYN
ev $D/shipped_s1_dyn runs/recommended/seed_1/smoothing $DYN
ev $D/friction_s0_dyn runs/recommended_friction/smoothing $DYN
ev $D/friction_s1_dyn runs/recommended_friction/smoothing_seed1 $DYN
# the two new stages side by side
for st in smoothing smoothing_seed1; do
  python -m rs_panda_grasp.curriculum $D/recommended_dynamics.yaml --runs-dir /tmp/dyn_runs --stages $st --no-progress > $D/train_$st.log 2>&1 &
done; wait
for s in s0:smoothing s1:smoothing_seed1; do
  P=/tmp/dyn_runs/recommended_dynamics/${s#*:}
  ev $D/dynamics_${s%%:*}_none $P
  ev $D/dynamics_${s%%:*}_dyn $P $DYN
  ev $D/dynamics_${s%%:*}_f03 $P --perturb grasp_friction_scale=0.3
  ev $D/dynamics_${s%%:*}_f01 $P --perturb grasp_friction_scale=0.1
  python -m rs_panda_grasp.stress $P ${R% --workers 1} --workers 1 --conditions delay_20ms object_offset_10mm mass_x4 --out $D/stress_${s%%:*}
done
# the unknown cell with 900 steps (3.6 s) instead of the default 600 (2.4 s); three times the mass, two episodes
ev $D/horizon/friction_s0_dyn_h900 runs/recommended_friction/smoothing $DYN --env-option horizon=900
ev $D/horizon/teacher_dyn_h900 "$T,lift_speed=0.2" $DYN --env-option horizon=900
python $D/horizon/heavy_lift_delay.py > $D/horizon/heavy_lift_delay.txt
python $D/combine.py
