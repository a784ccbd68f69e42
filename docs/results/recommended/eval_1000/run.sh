#!/bin/bash
cd /work/main
R='--env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02'
O=/tmp/large
ev() { name=$1; shift; /usr/bin/time -f "$name wall %e s" .venv/bin/python -m rs_panda_grasp.evaluate "$@" --episodes 1000 --seed 424242 --workers 2 --json $O/$name.json > $O/$name.txt 2>&1; tail -1 $O/$name.txt; }
ev s1_smoothing_any_R runs/recommended/seed_1/smoothing --env PandaGraspAnyObject $R
ev s0_base_cube_R runs/recommended/base --env PandaGraspCube $R
ev s0_base_nominal_noise runs/recommended/base --env PandaGraspCube --env-option joint_noise=0.02
ev s0_smoothing_any_R runs/recommended/smoothing --env PandaGraspAnyObject $R
ev s1_base_cube_R runs/recommended/seed_1/base --env PandaGraspCube $R
ev s1_base_nominal_noise runs/recommended/seed_1/base --env PandaGraspCube --env-option joint_noise=0.02
echo ALLDONE
# Added 2026-12-22 (twenty-seventh session), into this folder, one worker each, two at a time side by side:
R1='--episodes 1000 --seed 424242 --workers 1'
ev1() { name=$1; shift; OMP_NUM_THREADS=1 /usr/bin/time -f "wall %e s" .venv/bin/python -m rs_panda_grasp.evaluate "$@" $R1 --json docs/results/recommended/eval_1000/$name.json > docs/results/recommended/eval_1000/$name.txt 2>&1; }
OBST='--env PandaGraspObstacles --env-option object_xy_range=[0.0,0.0] --env-option joint_noise=0.02'
ev1 s0_obstacles_obstacle_scene runs/recommended/obstacles $OBST & ev1 s1_obstacles_obstacle_scene runs/recommended/seed_1/obstacles $OBST & wait
ev1 s0_obstacles_any_R runs/recommended/obstacles --env PandaGraspAnyObject $R & ev1 s1_obstacles_any_R runs/recommended/seed_1/obstacles --env PandaGraspAnyObject $R & wait
ev1 s0_redundancy_any_R runs/recommended/redundancy --env PandaGraspAnyObject $R & ev1 s1_redundancy_any_R runs/recommended/seed_1/redundancy --env PandaGraspAnyObject $R & wait
