#!/bin/bash
# Table 3 from the blind, cube-twice bases (runs/recommended_blind_cube2/[seed_1/]base): the adapted stages and the base
# zero shot (docs/results/table3_eval.sh). Trained first with
# `python -m rs_panda_grasp.curriculum docs/results/blind_cube2/table3[_seed1].yaml` (runs/ by default).
#   bash docs/results/blind_cube2/table3/run.sh SEED     (0 or 1)
cd "$(dirname "$0")/../../../.." || exit 1
s=${1:?run.sh SEED (0 or 1)}
if [ "$s" = 0 ]; then bash docs/results/table3_eval.sh docs/results/blind_cube2/table3 runs/recommended_blind_cube2_table3 runs/recommended_blind_cube2/base s0_
else bash docs/results/table3_eval.sh docs/results/blind_cube2/table3 runs/recommended_blind_cube2_table3_seed1 runs/recommended_blind_cube2/seed_1/base s1_; fi
