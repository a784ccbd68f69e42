#!/bin/bash
# configs/recommended.yaml trained again with today's code (2026-12-22), to see what "reproduces" means now:
#   python -m rs_panda_grasp.curriculum configs/recommended.yaml --runs-dir /tmp/rec2 --seed 2
# (seed 2: its base was trained on 2026-12-17 too, docs/results/recommended/base_eval_mean_rounds4/runs/seed_2/;
# its obstacle stage trained by the same command in the next session, the same day). The stages' records are in runs/ beside this file.
# then the base rows of the shipped bases (docs/results/recommended/base_eval_mean_rounds4/: 200 episodes from q0,
# seeds 424242-424441, one worker), or a fine-tuning stage's any-object row:
#   bash docs/results/recommended/rerun_2026-12-22/run.sh RUN_DIR PREFIX   (e.g. /tmp/rec2/recommended/seed_2/base s2_base)
# Seed 4 (twenty-ninth session, a seed no earlier run used), the base only:
#   python -m rs_panda_grasp.curriculum configs/recommended.yaml --runs-dir /tmp/rec4 --seed 4 --stages base
#   bash docs/results/recommended/rerun_2026-12-22/run.sh /tmp/rec4/recommended/seed_4/base s4_base
# and each other Table 1 object on R (s4_base_<ENV>_R), for ENV in PandaGraspSmallCube PandaGraspCylinder PandaGraspScrewdriver:
#   python -m rs_panda_grasp.evaluate /tmp/rec4/recommended/seed_4/base --env ENV --env-option "object_xy_range=[0.08,0.08]" \
#     --env-option joint_noise=0.02 --episodes 200 --seed 424242 --workers 1 --json s4_base_ENV_R.json
# Seeds 5 and 6 (thirtieth session, seeds no earlier run used), the base only, the same way as seed 4:
#   python -m rs_panda_grasp.curriculum configs/recommended.yaml --runs-dir /tmp/recK --seed K --stages base
#   bash docs/results/recommended/rerun_2026-12-22/run.sh /tmp/recK/recommended/seed_K/base sK_base
# (and each other Table 1 object on R as for seed 4); every candidate checkpoint held out:
#   docs/results/recommended/selection_oracle/run.sh
cd "$(dirname "$0")/../../../.." || exit 1
dir=${1:?run.sh RUN_DIR PREFIX}; p=${2:?prefix}; D=docs/results/recommended/rerun_2026-12-22
R='--env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02'
N='--episodes 200 --seed 424242 --workers 1'
ev() { name=$1; shift; [ -f $D/$name.json ] && return; OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate "$@" $N --json $D/$name.json > $D/$name.txt 2>&1; tail -1 $D/$name.txt; }
if [ "$(basename $dir)" = base ]; then
  ev ${p}_cube_R $dir --env PandaGraspCube $R
  ev ${p}_cube_noise $dir --env PandaGraspCube --env-option joint_noise=0.02
  ev ${p}_any_R $dir --env PandaGraspAnyObject $R   # what the smoothing stage's shares are of (run after the stages' rows)
elif [ "$(basename $dir)" = obstacles ]; then  # the paper's obstacle scene with 2% noise, R, R with the cylinders (README's rows)
  ev ${p}_obstacle_scene $dir --env PandaGraspObstacles --env-option object_xy_range=[0.0,0.0] --env-option joint_noise=0.02
  ev ${p}_any_R $dir --env PandaGraspAnyObject $R
  ev ${p}_any_R_cylinders $dir --env PandaGraspAnyObjectObstacles $R
else  # a fine-tuning stage: any Table 1 object on R (lifts, band, smoothness), as the shipped stages' rows
  ev ${p}_any_R $dir --env PandaGraspAnyObject $R
fi
