#!/bin/bash
# validation probe, second condition: the nominal cube with 2% joint noise, 100 episodes, seeds 700000+
cd /work/main
out=/tmp/val_probe_noise; mkdir -p $out
for s in 0 1; do
  B=/tmp/long_runs/recommended_mean_rounds_long/seed_$s/base; L=$B/last
  for c in 115200 211200 307200 403200 518400 614400 710400 806400 902400 1017600 1113600 last; do
    p=$B/checkpoints/step_$c; [ $c = last ] && p=$L
    .venv/bin/python -m rs_panda_grasp.evaluate $p --env PandaGraspCube --env-option joint_noise=0.02 --episodes 100 --seed 700000 --workers 1 --json $out/s${s}_$c.json 2>&1 | grep "success  " | sed "s/^/s$s $c: /"
  done
done
