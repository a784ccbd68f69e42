#!/bin/bash
# Each leave-one-out base (configs/recommended_leave_one_out.yaml, training seed 0) on the Table 1 object it never
# met, in that object's own task on R (+-8 cm, 2% joint noise, from q0), 200 episodes, seeds 424242-424441: the
# command and seeds of the shipped base's rows (docs/results/recommended/base_eval_mean_rounds4/), so that the two
# compare episode for episode. Then on the novel objects (docs/results/novel_objects/). RUNS: where the runs are
# (these records were made with RUNS=/tmp/loo_runs/recommended_leave_one_out, where they trained, and their paths then
# set to the shipped copies, which give the recorded returns: see the README).
# without_cylinder's two were run from the shipped copy with --workers 2 (each episode is its seed's, whatever the
# worker count).
#   run.sh STAGE...            training seed 0 (RUNS/STAGE -> STAGE_*.json)
#   SEED=1 run.sh STAGE...     training seed 1 (curriculum --seed 1: RUNS/seed_1/STAGE -> seed_1_STAGE_*.json); these
#                              records were made with RUNS=/tmp/loo1_runs/recommended_leave_one_out, two at a time.
cd "$(dirname "$0")/../../.." || exit 1
D=docs/results/leave_one_out
RUNS=${RUNS:-runs/recommended_leave_one_out}
R='--env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02 --episodes 200 --seed 424242 --workers 1'
ev() { name=$1; shift; [ -f $D/$name.json ] && return; OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate "$@" $R --json $D/$name.json > $D/$name.txt 2>&1; tail -1 $D/$name.txt; }
SEED=${SEED:-0}
if [ "$SEED" = 0 ]; then dir=$RUNS; p=; else dir=$RUNS/seed_$SEED; p=seed_${SEED}_; fi
for stage in "$@"; do
  case $stage in
    without_cube) task=PandaGraspCube ;;
    without_small_cube) task=PandaGraspSmallCube ;;
    without_cylinder) task=PandaGraspCylinder ;;
    without_screwdriver) task=PandaGraspScrewdriver ;;
  esac
  ev ${p}${stage}_heldout $dir/$stage --env $task
  ev ${p}${stage}_novel $dir/$stage --env PandaGraspNovelObject
done
