#!/bin/bash
# Training the smoothing stage for an unknown grasp friction (2026-12-21): what produced the records here.
# Run from the repository root. The evaluations ran on the training folders before the copy to runs/.
set -eu
R='--env PandaGraspAnyObject --env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02 --episodes 200 --seed 424242 --workers 1'
T="teacher:limit_push=2.0,descend_funnel=4.0,lift_to=0.4,approach_height=0.03,descend_cone=0.6,max_speed=0.25,brake_deceleration=2.0,joint_acceleration_limit=4.0,lift_speed=0.2,upper_arm_roll_weight=0.1,forearm_roll_weight=0.2,shoulder_lift=true"
ev() { out=$1; pol=$2; shift 2; python -m rs_panda_grasp.evaluate $pol $R "$@" --json $out.json > $out.txt; }
D=docs/results/friction
# the shipped stages' own teacher at a tenth of the friction (60 episodes, 2 workers)
python -m rs_panda_grasp.evaluate "$T" --env PandaGraspAnyObject --env-option "object_xy_range=[0.08,0.08]" \
  --env-option joint_noise=0.02 --perturb grasp_friction_scale=0.1 --episodes 60 --seed 424242 --workers 2 --json $D/first/teacher_f01.json
# the shipped smoothing stages at 0.3x and 0.1x (seed 0 at 0.1x is docs/results/stress/s0_smoothing/friction_x0.1.json)
ev $D/first/shipped_s1_f01 runs/recommended/seed_1/smoothing --perturb grasp_friction_scale=0.1
ev $D/first/shipped_s0_f03 runs/recommended/smoothing --perturb grasp_friction_scale=0.3
ev $D/first/shipped_s1_f03 runs/recommended/seed_1/smoothing --perturb grasp_friction_scale=0.3
# first try, without the funnel ceiling (its two stages side by side), then its evaluations
for st in smoothing smoothing_seed1; do
  python -m rs_panda_grasp.curriculum $D/first/recommended_friction_no_ceiling.yaml --runs-dir /tmp/fr_runs --stages $st --no-progress > $D/first/$st/train.log 2>&1 &
done; wait
for s in s0:smoothing s1:smoothing_seed1; do
  ev $D/first/friction_${s%%:*}_none /tmp/fr_runs/recommended_friction/${s#*:}
  ev $D/first/friction_${s%%:*}_f01 /tmp/fr_runs/recommended_friction/${s#*:} --perturb grasp_friction_scale=0.1
  ev $D/first/friction_${s%%:*}_f03 /tmp/fr_runs/recommended_friction/${s#*:} --perturb grasp_friction_scale=0.3
done
# the shipped config (with funnel_ceiling 0.04; trained as run recommended_friction_ceiling, the same config
# under another name); output copied to runs/recommended_friction/ (without checkpoints/)
for st in smoothing smoothing_seed1; do
  python -m rs_panda_grasp.curriculum configs/recommended_friction.yaml --runs-dir /tmp/fr_ceiling_runs --stages $st --no-progress > $D/ceiling/train_$st.log 2>&1 &
done; wait
for s in s0:smoothing s1:smoothing_seed1; do
  P=/tmp/fr_ceiling_runs/recommended_friction/${s#*:}
  ev $D/ceiling/ceil_friction_${s%%:*}_none $P
  ev $D/ceiling/ceil_friction_${s%%:*}_f01 $P --perturb grasp_friction_scale=0.1
  ev $D/ceiling/ceil_friction_${s%%:*}_f03 $P --perturb grasp_friction_scale=0.3
  python -m rs_panda_grasp.stress $P ${R% --workers 1} --workers 1 --conditions delay_20ms object_offset_10mm mass_x4 --out $D/ceiling/stress_${s%%:*}
done
python -m rs_panda_grasp.stress runs/recommended/seed_1/smoothing ${R% --workers 1} --workers 2 \
  --conditions delay_20ms object_offset_10mm mass_x4 --out $D/shipped_s1_stress
python $D/combine.py
