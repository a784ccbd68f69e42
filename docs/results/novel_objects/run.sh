#!/bin/bash
# Zero-shot on objects outside Table 1: every shipped policy of the recommended chain (seeds 0 and 1), and the
# base stage's teacher, on PandaGraspNovelObject over R (+-8 cm, 2% joint noise, from q0), 200 episodes,
# seeds 424242-424441 (40 or so per object). Outputs beside this file.
cd "$(dirname "$0")/../../.." || exit 1
D=docs/results/novel_objects
R='--env PandaGraspNovelObject --env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02 --episodes 200 --seed 424242 --workers 1'
ev() { name=$1; shift; [ -f $D/$name.json ] && return; OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate "$@" $R --json $D/$name.json > $D/$name.txt 2>&1; tail -1 $D/$name.txt; }
ev s0_base runs/recommended/base
ev s1_base runs/recommended/seed_1/base
ev teacher_base "teacher:limit_push=2.0,descend_funnel=4.0"
ev s0_obstacles runs/recommended/obstacles
ev s1_obstacles runs/recommended/seed_1/obstacles
ev s0_smoothing runs/recommended/smoothing
ev s1_smoothing runs/recommended/seed_1/smoothing
echo ALLDONE
# the smoothing stage's ball misses are slow lifts (a traced miss, seed 424264, rises 8 cm by step 600): the same
# 200 episodes with 900-step episodes (3.6 s)
ev s0_smoothing_h900 runs/recommended/smoothing --env-option horizon=900
echo ALLDONE
