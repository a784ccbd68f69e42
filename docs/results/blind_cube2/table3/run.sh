#!/bin/bash
# Table 3 from the blind, cube-twice bases (runs/recommended_blind_cube2/[seed_1/]base): the adapted stages and the base
# zero shot, 200 episodes from q0, seeds 424242-424441, +-2 cm around the displaced spot and 2% joint noise.
# Trained first with `python -m rs_panda_grasp.curriculum docs/results/blind_cube2/table3[_seed1].yaml` (runs/ by default).
#   bash docs/results/blind_cube2/table3/run.sh SEED     (0 or 1)
cd "$(dirname "$0")/../../../.." || exit 1
export OMP_NUM_THREADS=1
O=docs/results/blind_cube2/table3
J='--env-option object_xy_range=[0.02,0.02] --env-option joint_noise=0.02 --episodes 200 --seed 424242 --workers 1'
ev() { name=$1; shift; [ -f $O/$name.json ] && return; .venv/bin/python -m rs_panda_grasp.evaluate "$@" $J --json $O/$name.json > $O/$name.txt 2>&1; echo "$name $(tail -n 1 $O/$name.txt)"; }
s=${1:?run.sh SEED (0 or 1)}
if [ "$s" = 0 ]; then T=runs/recommended_blind_cube2_table3; base=runs/recommended_blind_cube2/base; p=s0_
else T=runs/recommended_blind_cube2_table3_seed1; base=runs/recommended_blind_cube2/seed_1/base; p=s1_; fi
ev ${p}offset10_adapted_200 $T/offset10 --env PandaGraspCube --env-option "object_offset=[0.0,0.1]"
ev ${p}offset20_adapted_200 $T/offset20 --env PandaGraspCube --env-option "object_offset=[0.0,0.2]"
ev ${p}moving_adapted_200 $T/moving --env PandaGraspMovingCube --env-option conveyor_speed=0.1
ev ${p}offset10_base_200 $base --env PandaGraspCube --env-option "object_offset=[0.0,0.1]"
ev ${p}offset20_base_200 $base --env PandaGraspCube --env-option "object_offset=[0.0,0.2]"
ev ${p}moving_base_200 $base --env PandaGraspMovingCube --env-option conveyor_speed=0.1
