#!/bin/bash
# Table 3's rows for one training seed: the adapted stages and the base zero shot, 200 episodes from q0, seeds
# 424242-424441, +-2 cm around the displaced spot and 2% joint noise (the commands of docs/results/*/table3/).
#   bash docs/results/table3_eval.sh OUT_DIR TABLE3_RUN_DIR BASE_DIR PREFIX
# Run from the repository root (or a worktree of it); records already in OUT_DIR are kept, not re-measured.
O=${1:?table3_eval.sh OUT_DIR TABLE3_RUN_DIR BASE_DIR PREFIX}; T=${2:?TABLE3_RUN_DIR}; base=${3:?BASE_DIR}; p=${4:?PREFIX}
mkdir -p "$O"
J='--env-option object_xy_range=[0.02,0.02] --env-option joint_noise=0.02 --episodes 200 --seed 424242 --workers 1'
ev() { name=$1; shift; [ -f $O/$name.json ] && return; OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate "$@" $J --json $O/$name.json > $O/$name.txt 2>&1; echo "$name $(tail -n 1 $O/$name.txt)"; }
ev ${p}offset10_adapted_200 $T/offset10 --env PandaGraspCube --env-option "object_offset=[0.0,0.1]"
ev ${p}offset20_adapted_200 $T/offset20 --env PandaGraspCube --env-option "object_offset=[0.0,0.2]"
ev ${p}moving_adapted_200 $T/moving --env PandaGraspMovingCube --env-option conveyor_speed=0.1
ev ${p}offset10_base_200 $base --env PandaGraspCube --env-option "object_offset=[0.0,0.1]"
ev ${p}offset20_base_200 $base --env PandaGraspCube --env-option "object_offset=[0.0,0.2]"
ev ${p}moving_base_200 $base --env PandaGraspMovingCube --env-option conveyor_speed=0.1
