#!/bin/bash
# A base recipe's variant (and its fine-tuning stages) beside the shipped bases (trained on the four Table 1 objects, seeing the object's
# orientation), 200 episodes from q0, seeds 424242-424441: the commands and episodes of the shipped bases' rows
# (docs/results/recommended/base_eval_mean_rounds4/, docs/results/novel_objects/, docs/results/leave_one_out/).
#   D=docs/results/primitives RUNS=/tmp/prim_runs/recommended_primitives docs/results/base_variant_eval.sh base [SEED]
#   D=docs/results/no_object_orientation RUNS=/tmp/blind_runs/recommended_no_object_orientation ... base [SEED]
# RUNS: where the run is (these records were made with RUNS under /tmp, where they trained; see the README for the
# shipped copies, runs/recommended_primitives and runs/recommended_no_object_orientation).
#   base [SEED]                  the novel objects on R, each Table 1 object on R in its own task, the nominal cube
#                                with 2% joint noise
#   without_screwdriver [SEED]   the held-out screwdriver on R, the novel objects on R
#   base_any [SEED]              the base on any Table 1 object on R (what the fine-tuning stages are measured against)
#   redundancy|smoothing [SEED]  a fine-tuning stage: any Table 1 object on R, the novel objects on R
#   obstacles [SEED]             the paper's obstacle scene (the cube at its spot, 2% joint noise), any Table 1 object on
#                                R without and with the cylinders, the novel objects on R
#   (the shipped chain's rows: docs/results/recommended/chain_weight3/run.sh)
# SEED 0 (default), or K of curriculum --seed K: RUNS/seed_K/STAGE, records prefixed seed_K_.
cd "$(dirname "$0")/../.." || exit 1
D=${D:?set D, the records folder}
RUNS=${RUNS:?set RUNS, the run folder}
mkdir -p $D
R='--env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02'
N='--episodes 200 --seed 424242 --workers 1'
ev() { name=$1; shift; [ -f $D/$name.json ] && return; OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate "$@" $N --json $D/$name.json > $D/$name.txt 2>&1; tail -1 $D/$name.txt; }
stage=${1:?base_variant_eval.sh STAGE [SEED] (stages above)}
trained=${stage%_any}  # base_any evaluates the base stage
seed=${2:-0}
if [ "$seed" != 0 ]; then dir=$RUNS/seed_$seed/$trained; p=seed_${seed}_; else dir=$RUNS/$trained; p=; fi
case $stage in
  base)
    ev ${p}base_novel $dir --env PandaGraspNovelObject $R
    ev ${p}base_cube_R $dir --env PandaGraspCube $R
    ev ${p}base_cube_noise $dir --env PandaGraspCube --env-option joint_noise=0.02
    for task in PandaGraspSmallCube PandaGraspCylinder PandaGraspScrewdriver; do ev ${p}base_${task}_R $dir --env $task $R; done ;;
  without_screwdriver)
    ev ${p}without_screwdriver_heldout $dir --env PandaGraspScrewdriver $R
    ev ${p}without_screwdriver_novel $dir --env PandaGraspNovelObject $R ;;
  base_any)
    ev ${p}base_any_R $dir --env PandaGraspAnyObject $R ;;
  redundancy|smoothing)
    ev ${p}${stage}_any_R $dir --env PandaGraspAnyObject $R
    ev ${p}${stage}_novel $dir --env PandaGraspNovelObject $R ;;
  obstacles)
    ev ${p}obstacles_obstacle_scene $dir --env PandaGraspObstacles --env-option "object_xy_range=[0.0,0.0]" --env-option joint_noise=0.02
    ev ${p}obstacles_any_R $dir --env PandaGraspAnyObject $R
    ev ${p}obstacles_any_R_with_obstacles $dir --env PandaGraspAnyObjectObstacles $R
    ev ${p}obstacles_novel $dir --env PandaGraspNovelObject $R ;;
  *) echo "unknown stage $stage" >&2; exit 2 ;;
esac
