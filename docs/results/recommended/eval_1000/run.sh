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
