#!/bin/bash
# The obstacle stage trained for a camera's calibration offset (2026-12-22, twenty-seventh session): what produced
# the records here. Run from the repository root, the venv on PATH (PATH=.venv/bin:$PATH). Training ran the two stages side by side; the evaluations ran
# on the training folders (RUNS) before the copy to runs/recommended_calibration/ (without checkpoints/, last/,
# tensorboard/), two at a time, one worker each.
set -u
D=docs/results/calibration
RUNS=${RUNS:-/tmp/cal_runs/recommended_calibration}
if [ "${1:-}" = train ]; then
  for st in obstacles obstacles_seed1; do
    OMP_NUM_THREADS=1 python -m rs_panda_grasp.curriculum configs/recommended_calibration.yaml --runs-dir "${RUNS%/*}" --stages $st --no-progress > $D/train_$st.log 2>&1 &
  done; wait; exit 0
fi
E='--episodes 200 --seed 424242 --workers 1 --env-option joint_noise=0.02'
R='--env PandaGraspAnyObject --env-option object_xy_range=[0.08,0.08]'
ev() { out=$1; shift; [ -f $D/$out.json ] && return; OMP_NUM_THREADS=1 python -m rs_panda_grasp.evaluate "$@" $E --json $D/$out.json > $D/$out.txt 2>&1; }
for s in 0 1; do
  P=$RUNS/obstacles; [ $s = 1 ] && P=$RUNS/obstacles_seed1
  S=runs/recommended/obstacles; [ $s = 1 ] && S=runs/recommended/seed_1/obstacles
  ev s${s}_offset10 $P $R --perturb object_position_bias=0.01 &
  ev s${s}_any_R $P $R &
  wait
  ev s${s}_offset5 $P $R --perturb object_position_bias=0.005 &
  ev s${s}_offset20 $P $R --perturb object_position_bias=0.02 &
  wait
  ev s${s}_obstacle_scene $P --env PandaGraspObstacles --env-option "object_xy_range=[0.0,0.0]" &
  ev s${s}_any_R_with_obstacles $P --env PandaGraspAnyObjectObstacles --env-option object_xy_range=[0.08,0.08] &
  wait
  ev shipped_s${s}_offset20 $S $R --perturb object_position_bias=0.02
done
