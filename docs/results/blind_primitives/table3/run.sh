#!/bin/bash
# The record of how docs/results/blind_primitives/table3/ was measured (the runs trained under /tmp/bp_t3_runs, the bases
# under /tmp/bp_runs, linked as runs/recommended_blind_primitives in the worktree; shipped copies under runs/).
# Table 3 from the blind-primitives bases, seed 0 then seed 1, then their evaluations (adapted and the base zero-shot)
cd /tmp/wt_bp
export PYTHONPATH=/tmp/wt_bp OMP_NUM_THREADS=1
for s in 0 1; do
  if [ $s = 0 ]; then cfg=configs/table3/recommended_blind_primitives.yaml; run=recommended_blind_primitives_table3; base=runs/recommended_blind_primitives/base; p=s0_
  else cfg=configs/table3/recommended_blind_primitives_seed1.yaml; run=recommended_blind_primitives_table3_seed1; base=runs/recommended_blind_primitives/seed_1/base; p=s1_; fi
  .venv/bin/python -m rs_panda_grasp.curriculum $cfg --runs-dir /tmp/bp_t3_runs --no-progress > /tmp/bp_t3_train_s$s.log 2>&1
  bash docs/results/table3_eval.sh /tmp/bp_t3_results /tmp/bp_t3_runs/$run $base $p   # (these six rows were inline here)
done
echo T3_DONE
