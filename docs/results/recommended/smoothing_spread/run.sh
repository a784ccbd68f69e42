#!/bin/bash
# Run-to-run spread of the smoothing stage (weight 3.0): the shipped recipe trained again from seed 0's
# shipped redundancy stage with training seeds 2 and 3 (the curriculum's --seed k; the redundancy and base
# stages copied in as seed_k's, so only the smoothing stage's own seed differs), then evaluated on the
# same 200 held-out episodes as the shipped stages (any object on R, seeds 424242-424441).
# Run from the repository root; about 18 min of training and 4-5 min of evaluation per seed alone.
set -eu
R='--env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02'
for s in 2 3; do
  mkdir -p /tmp/spread_runs/recommended/seed_$s
  cp -rn runs/recommended/base runs/recommended/redundancy /tmp/spread_runs/recommended/seed_$s/
  python -m rs_panda_grasp.curriculum configs/recommended.yaml --runs-dir /tmp/spread_runs --seed $s --stages smoothing --no-progress > seed${s}_train.log 2>&1
  python -m rs_panda_grasp.evaluate /tmp/spread_runs/recommended/seed_$s/smoothing --env PandaGraspAnyObject $R --episodes 200 --seed 424242 --workers 1 --json s${s}_smoothing_any_R.json > s${s}_smoothing_any_R.txt
done
