#!/bin/bash
# The 512-512 policy-network probe (config.yaml beside this file), paired with recommended.yaml's own seed-2 base
# trained on the same machine the same day (docs/results/recommended/rerun_2026-12-22/):
#   python -m rs_panda_grasp.curriculum docs/results/recommended/probe_pi512/config.yaml --runs-dir /tmp/p512 --seed 2 --stages base
# then 200 episodes from q0, seeds 424242-424441, one worker each (the rows of the rerun's run.sh), for the selected
# base and for both widths' DAgger clones (checkpoints/step_0, before PPO):
#   bash docs/results/recommended/probe_pi512/run.sh /tmp/p512/probe_pi512/seed_2/base /tmp/rec2/recommended/seed_2/base
cd "$(dirname "$0")/../../../.." || exit 1
wide=${1:?run.sh PI512_BASE_DIR PI256_BASE_DIR}; narrow=${2:?PI256_BASE_DIR}
D=docs/results/recommended/probe_pi512
R='--env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02'
N='--episodes 200 --seed 424242 --workers 1'
ev() { name=$1; shift; [ -f $D/$name.json ] && return; OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate "$@" $N --json $D/$name.json > $D/$name.txt 2>&1; tail -1 $D/$name.txt; }
ev seed_2_cube_R $wide --env PandaGraspCube $R
ev seed_2_cube_noise $wide --env PandaGraspCube --env-option joint_noise=0.02
ev seed_2_pi512_clone_cube_R $wide/checkpoints/step_0 --env PandaGraspCube $R
ev seed_2_pi256_clone_cube_R $narrow/checkpoints/step_0 --env PandaGraspCube $R
