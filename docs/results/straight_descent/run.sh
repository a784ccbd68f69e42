#!/bin/bash
# The base trained with a straight-descending teacher (configs/recommended_straight_descent.yaml, training seed 0)
# beside the shipped base (seed 0, trained with the descent funnel), 200 episodes from q0, seeds 424242-424441:
# the novel objects on R (docs/results/novel_objects/s0_base.* is the shipped base's), the 6 cm cube on R and the
# nominal cube with 2% joint noise (the shipped base's: docs/results/recommended/base_eval_mean_rounds4/), and the
# straight-descending teacher itself on the novel objects. RUNS: where the run is (these records were made with
# RUNS=/tmp/sd_runs/recommended_straight_descent, where it trained; see the README for the shipped copy).
#   run.sh teacher | run.sh policy | run.sh policy 1
# clone_*: the same commands on the stage's DAgger clone (checkpoints/step_0, before PPO; not shipped), run from
# /tmp/sd_runs/recommended_straight_descent/base/checkpoints/step_0 while its PPO trained; seed_1_clone_* likewise from
# seed_1/base/checkpoints/step_0. seed_1_base_cube_R and seed_1_base_cube_noise were run as these commands side by side.
cd "$(dirname "$0")/../../.." || exit 1
D=docs/results/straight_descent
RUNS=${RUNS:-runs/recommended_straight_descent}
R='--env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02'
N='--episodes 200 --seed 424242 --workers 1'
ev() { name=$1; shift; [ -f $D/$name.json ] && return; OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate "$@" $N --json $D/$name.json > $D/$name.txt 2>&1; tail -1 $D/$name.txt; }
case "${1:-policy}" in
  teacher) ev teacher_novel "teacher:limit_push=2.0" --env PandaGraspNovelObject $R ;;
  policy)  # run.sh policy [1]: training seed 0 (default) or 1 (curriculum --seed 1: RUNS/seed_1/base)
    if [ "${2:-0}" = 1 ]; then stage=$RUNS/seed_1/base; p=seed_1_; else stage=$RUNS/base; p=; fi
    ev ${p}base_novel $stage --env PandaGraspNovelObject $R
    ev ${p}base_cube_R $stage --env PandaGraspCube $R
    ev ${p}base_cube_noise $stage --env PandaGraspCube --env-option joint_noise=0.02
    for task in PandaGraspSmallCube PandaGraspCylinder PandaGraspScrewdriver; do ev ${p}base_${task}_R $stage --env $task $R; done ;;
esac
