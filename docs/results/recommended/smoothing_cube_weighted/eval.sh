#!/bin/bash
# 200 held-out episodes of any object on R for each new smoothing stage (one worker each, run side by side)
cd /work/main
R='--env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02'
O=/tmp/cw_runs/eval; mkdir -p $O
.venv/bin/python -m rs_panda_grasp.evaluate /tmp/cw_runs/recommended/smoothing --env PandaGraspAnyObject $R --episodes ${N:-200} --seed 424242 --workers 1 --json $O/s0_smoothing_any_R_${N:-200}.json > $O/s0_smoothing_any_R_${N:-200}.txt 2>&1 &
.venv/bin/python -m rs_panda_grasp.evaluate /tmp/cw_runs/recommended/seed_1/smoothing --env PandaGraspAnyObject $R --episodes ${N:-200} --seed 424242 --workers 1 --json $O/s1_smoothing_any_R_${N:-200}.json > $O/s1_smoothing_any_R_${N:-200}.txt 2>&1 &
wait
