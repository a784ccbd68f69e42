#!/bin/bash
# The smoothing teacher's descent-funnel ceiling (ScriptedGrasp.funnel_ceiling; 0 = the approach height,
# 3 cm, the shipped teacher) on the 6 cm cube on R: a sweep on seeds 424242-424441, then the pick (0.04)
# and the shipped teacher side by side on seeds 600000-600199, which no config or evaluation had used.
# Then a smoothing stage trained with it (recommended_ceiling.yaml beside this file: configs/recommended.yaml
# with funnel_ceiling 0.04 in the smoothing teacher) from seed 0's shipped redundancy stage.
set -eu
R='--env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02'
T="teacher:limit_push=2.0,descend_funnel=4.0,lift_to=0.4,approach_height=0.03,descend_cone=0.6,max_speed=0.25,brake_deceleration=2.0,joint_acceleration_limit=4.0,lift_speed=0.2,upper_arm_roll_weight=0.1,forearm_roll_weight=0.2,shoulder_lift=true"
ev() { out=$1; shift; python -m rs_panda_grasp.evaluate "$@" --env PandaGraspCube $R --episodes 200 --workers 1 --json $out.json > $out.txt; }
for c in 0.035 0.04 0.05 0.08; do ev cube_ceiling${c/./} "$T,funnel_ceiling=$c" --seed 424242; done
ev cube_ceiling004_s600000 "$T,funnel_ceiling=0.04" --seed 600000
ev cube_default_s600000 "$T" --seed 600000
mkdir -p /tmp/ceil_runs/recommended_ceiling && cp -r runs/recommended/base runs/recommended/redundancy /tmp/ceil_runs/recommended_ceiling/
python -m rs_panda_grasp.curriculum docs/results/recommended/teacher_ceiling/recommended_ceiling.yaml --runs-dir /tmp/ceil_runs --stages smoothing --no-progress > ceiling_train.log 2>&1
python -m rs_panda_grasp.evaluate /tmp/ceil_runs/recommended_ceiling/smoothing --env PandaGraspAnyObject $R --episodes 200 --seed 424242 --workers 1 --json s0_smoothing_any_R.json > s0_smoothing_any_R.txt
