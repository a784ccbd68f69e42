#!/usr/bin/env bash
# More variants of the smoothing teacher on the 6 cm cube on R (2026-12-24, thirty-second session), 100 episodes,
# seeds 31337-31436, as ../variants.sh. Each NAME.txt here is one row:
#   bash docs/results/blind_primitives/teacher_cube_anatomy/more_variants/run.sh NAME ",key=value,..."
# The w_* rows set all seven weights of the damped least squares at once (joints 1-7), which the shipped script
# cannot: probe_weights.patch reads them from PROBE_W in a scratch worktree (TREE=that worktree), e.g.
#   TREE=/tmp/wt_probe PROBE_W=1,1,0.1,1,0.2,0.5,0.1 bash .../run.sh w_A ""
# (w_ship = 1,1,0.1,1,0.2,1,1, the shipped weights; w_A 1,1,0.1,1,0.2,0.5,0.1; w_B 1,1,0.1,1,0.2,1,0.1; w_C 1,1,0.1,1,0.2,0.5,1).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(git -C "$here" rev-parse --show-toplevel)
tree=${TREE:-$repo}
T="teacher:limit_push=2.0,descend_funnel=4.0,lift_to=0.4,approach_height=0.03,descend_cone=0.6,max_speed=0.25,brake_deceleration=2.0,joint_acceleration_limit=4.0,lift_speed=0.2,upper_arm_roll_weight=0.1,forearm_roll_weight=0.2,shoulder_lift=true"
cd "$tree" && PYTHONPATH="$tree" OMP_NUM_THREADS=1 "$repo/.venv/bin/python" -m rs_panda_grasp.evaluate "$T$2" --env PandaGraspCube \
  --env-option "object_xy_range=[0.08,0.08]" --env-option joint_noise=0.02 --episodes 100 --seed 31337 --workers 1 > "$here/$1.txt" 2>&1
