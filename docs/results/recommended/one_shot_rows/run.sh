#!/bin/bash
# A one-shot policy on the rows the curriculum's obstacle stage is measured on (docs/results/base_variant_eval.sh
# obstacles): 200 episodes from q0, seeds 424242-424441.
#   bash docs/results/recommended/one_shot_rows/run.sh [POLICY [RECORDS [PREFIX]]]
# Default: configs/recommended_one_shot.yaml's policy (the paper's fixed obstacle scene), records here. The randomised
# one-shot's rows: run.sh runs/recommended_one_shot_randomised/[seed_1/]all_penalties
# docs/results/recommended/one_shot_randomised [seed_1_]
cd "$(dirname "$0")/../../../.." || exit 1
P=${1:-runs/recommended_one_shot/all_penalties}
D=${2:-docs/results/recommended/one_shot_rows}
p=${3:-}
N='--episodes 200 --seed 424242 --workers 1'
R='--env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02'
ev() { name=$p$1; shift; OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate $P "$@" $N --json $D/$name.json > $D/$name.txt 2>&1; tail -1 $D/$name.txt; }
ev obstacle_scene --env PandaGraspObstacles --env-option "object_xy_range=[0.0,0.0]" --env-option joint_noise=0.02
ev any_R --env PandaGraspAnyObject $R
ev any_R_with_obstacles --env PandaGraspAnyObjectObstacles $R
ev novel --env PandaGraspNovelObject $R
