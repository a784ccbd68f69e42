#!/bin/bash
# validation probe: every PPO checkpoint of the four 1.2M runs, the 6 cm cube on R, 100 episodes, seeds 700000+
cd /work/main
out=/tmp/val_probe; mkdir -p $out
for s in 0 1 2 3; do
  if [ $s -lt 2 ]; then B=/tmp/long_runs/recommended_mean_rounds_long/seed_$s/base; L=$B/last; else B=/tmp/mr_runs/recommended_mean_rounds/seed_$s/base; L=$B/final; fi
  for c in 115200 211200 307200 403200 518400 614400 710400 806400 902400 1017600 1113600 last; do
    p=$B/checkpoints/step_$c; [ $c = last ] && p=$L
    .venv/bin/python -m rs_panda_grasp.evaluate $p --env PandaGraspCube --env-option "object_xy_range=[0.08,0.08]" --env-option joint_noise=0.02 --episodes 100 --seed 700000 --workers 2 --json $out/s${s}_$c.json 2>&1 | grep "success  " | sed "s/^/s$s $c: /"
  done
done
