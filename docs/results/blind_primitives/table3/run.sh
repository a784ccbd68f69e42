#!/bin/bash
# The record of how docs/results/blind_primitives/table3/ was measured (the runs trained under /tmp/bp_t3_runs, the bases
# under /tmp/bp_runs, linked as runs/recommended_blind_primitives in the worktree; shipped copies under runs/).
# Table 3 from the blind-primitives bases, seed 0 then seed 1, then their evaluations (adapted and the base zero-shot)
cd /tmp/wt_bp
export PYTHONPATH=/tmp/wt_bp OMP_NUM_THREADS=1
O=/tmp/bp_t3_results; mkdir -p $O
J='--env-option object_xy_range=[0.02,0.02] --env-option joint_noise=0.02 --episodes 200 --seed 424242 --workers 1'
ev() { name=$1; shift; [ -f $O/$name.json ] && return; .venv/bin/python -m rs_panda_grasp.evaluate "$@" $J --json $O/$name.json > $O/$name.txt 2>&1; echo "$name $(tail -n 1 $O/$name.txt)"; }
for s in 0 1; do
  if [ $s = 0 ]; then cfg=configs/table3/recommended_blind_primitives.yaml; run=recommended_blind_primitives_table3; base=runs/recommended_blind_primitives/base; p=s0_
  else cfg=configs/table3/recommended_blind_primitives_seed1.yaml; run=recommended_blind_primitives_table3_seed1; base=runs/recommended_blind_primitives/seed_1/base; p=s1_; fi
  .venv/bin/python -m rs_panda_grasp.curriculum $cfg --runs-dir /tmp/bp_t3_runs --no-progress > /tmp/bp_t3_train_s$s.log 2>&1
  T=/tmp/bp_t3_runs/$run
  ev ${p}offset10_adapted_200 $T/offset10 --env PandaGraspCube --env-option "object_offset=[0.0,0.1]"
  ev ${p}offset20_adapted_200 $T/offset20 --env PandaGraspCube --env-option "object_offset=[0.0,0.2]"
  ev ${p}moving_adapted_200 $T/moving --env PandaGraspMovingCube --env-option conveyor_speed=0.1
  ev ${p}offset10_base_200 $base --env PandaGraspCube --env-option "object_offset=[0.0,0.1]"
  ev ${p}offset20_base_200 $base --env PandaGraspCube --env-option "object_offset=[0.0,0.2]"
  ev ${p}moving_base_200 $base --env PandaGraspMovingCube --env-option conveyor_speed=0.1
done
echo T3_DONE
