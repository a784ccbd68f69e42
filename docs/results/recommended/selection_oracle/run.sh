#!/bin/bash
# Every candidate checkpoint of a base run scored on the issue's two hardest rows, held out (200 episodes from q0,
# seeds 424242-424441, one worker): what a better checkpoint selection could gain at best.
#   bash docs/results/recommended/selection_oracle/run.sh RUN_DIR PREFIX   (RUN_DIR: a base stage with checkpoints/ and last/)
cd "$(dirname "$0")/../../../.." || exit 1
dir=${1:?run.sh RUN_DIR PREFIX}; p=${2:?prefix}; D=docs/results/recommended/selection_oracle
R='--env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02'
N='--episodes 200 --seed 424242 --workers 1'
ev() { name=$1; shift; [ -f $D/$name.json ] && return; OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate "$@" $N --json $D/$name.json > $D/$name.txt 2>&1; echo "$name: $(tail -1 $D/$name.txt)"; }
for c in $dir/checkpoints/step_* $dir/last; do
  n=$(basename $c)
  ev ${p}_${n}_cube_R $c --env PandaGraspCube $R
  ev ${p}_${n}_cube_noise $c --env PandaGraspCube --env-option joint_noise=0.02
done
