#!/bin/bash
# The obstacle stage trained for an unknown grasp friction (2026-12-21, eighteenth session): what produced the
# records here. Run from the repository root; the evaluations ran on the training folders before the copy to
# runs/recommended_friction_obstacles/ (without checkpoints/, last/, tensorboard/).
set -eu
D=docs/results/friction_obstacles
# the obstacle teacher on R with the cylinders always there, with friction and mass drawn, the funnel ceiling, neither (40 episodes)
T="teacher:limit_push=2.0,descend_funnel=4.0,lift_to=0.13,approach_height=0.05,max_speed=0.25,brake_deceleration=2.0,joint_acceleration_limit=6.0"
O='--env PandaGraspAnyObjectObstacles --env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02 --env-option obstacle_probability=1.0 --episodes 40 --seed 424242 --workers 1'
DYN='--env-option grasp_friction_range=[0.1,1.0] --env-option object_mass_range=[0.5,4.0]'
python -m rs_panda_grasp.evaluate "$T" $O $DYN > $D/teacher/obst_teacher_dyn.txt
python -m rs_panda_grasp.evaluate "$T,funnel_ceiling=0.04" $O $DYN > $D/teacher/obst_teacher_dyn_ceil.txt
python -m rs_panda_grasp.evaluate "$T" $O > $D/teacher/obst_teacher_nodyn.txt
for st in obstacles obstacles_seed1; do
  python -m rs_panda_grasp.curriculum configs/recommended_friction_obstacles.yaml --runs-dir /tmp/fo_runs --stages $st --no-progress > $D/train_$st.log 2>&1 &
done; wait
E='--episodes 200 --seed 424242 --workers 1 --env-option joint_noise=0.02'
R='--env PandaGraspAnyObject --env-option object_xy_range=[0.08,0.08]'
for s in s0:obstacles s1:obstacles_seed1; do
  P=/tmp/fo_runs/recommended_friction_obstacles/${s#*:}; o=$D/${s%%:*}
  python -m rs_panda_grasp.evaluate $P --env PandaGraspObstacles --env-option "object_xy_range=[0.0,0.0]" $E --json ${o}_obstacle_scene.json > ${o}_obstacle_scene.txt
  python -m rs_panda_grasp.evaluate $P $R $E --json ${o}_any_R.json > ${o}_any_R.txt
  python -m rs_panda_grasp.evaluate $P --env PandaGraspAnyObjectObstacles --env-option object_xy_range=[0.08,0.08] $E --json ${o}_any_R_with_obstacles.json > ${o}_any_R_with_obstacles.txt
  python -m rs_panda_grasp.evaluate $P $R $E --perturb grasp_friction_scale=0.1 --json ${o}_any_R_f01.json > ${o}_any_R_f01.txt
  python -m rs_panda_grasp.evaluate $P $R $E --perturb object_mass_scale=4.0 --json ${o}_any_R_mass_x4.json > ${o}_any_R_mass_x4.txt
done
