#!/bin/bash
# The shipped bases and redundancy stages from the authors' q0 without joint noise (the paper's start), any Table 1
# object anywhere in +-8 cm, 200 episodes, seeds 424242-424441: the joint-limit band where no start begins inside it.
cd "$(dirname "$0")/../../.." || exit 1
O=docs/results/band_without_noise
for s in 0 1; do
  if [ $s = 0 ]; then R=runs/recommended; else R=runs/recommended/seed_1; fi
  for stage in base redundancy; do
    OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate $R/$stage --env PandaGraspAnyObject \
      --env-option "object_xy_range=[0.08,0.08]" --episodes 200 --seed 424242 --workers 1 \
      --json $O/s${s}_${stage}_any_xy8.json > $O/s${s}_${stage}_any_xy8.txt 2>&1
  done
done
