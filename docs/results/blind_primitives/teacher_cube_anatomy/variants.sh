#!/usr/bin/env bash
# The smoothing teacher (configs/recommended_blind_primitives.yaml's and configs/recommended.yaml's smoothing stage) on
# the 6 cm cube on R, 100 episodes (seeds 31337-31436, not evaluation seeds), varied one idea at a time. Two of the
# ideas need options the shipped script lacks: teacher_variants.patch adds them (close_height: "close" also needs the
# grip site within this height above the grasp point; wrist_roll_weight: joint 7's weight in the damped least
# squares, like the two roll joints' weights). The patch is applied in a temporary worktree of the commit this
# folder was recorded at; nothing is installed.
#   bash docs/results/blind_primitives/teacher_cube_anatomy/variants.sh > docs/results/blind_primitives/teacher_cube_anatomy/variants.txt
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(git -C "$here" rev-parse --show-toplevel)
work=$(mktemp -d)
git -C "$repo" worktree add -f -q "$work/tree" HEAD
trap 'git -C "$repo" worktree remove --force "$work/tree"; rm -rf "$work"' EXIT
git -C "$work/tree" apply "$here/teacher_variants.patch"
T="teacher:limit_push=2.0,descend_funnel=4.0,lift_to=0.4,approach_height=0.03,descend_cone=0.6,max_speed=0.25,brake_deceleration=2.0,joint_acceleration_limit=4.0,lift_speed=0.2,upper_arm_roll_weight=0.1,forearm_roll_weight=0.2,shoulder_lift=true"
for variant in "" ",upper_arm_roll_weight=1.0,forearm_roll_weight=1.0" ",orientation_gain=6.0" ",limit_margin=0.18" \
               ",wrist_roll_weight=0.05" ",wrist_roll_weight=0.01" ",close_height=0.008" ",close_height=0.008,wrist_roll_weight=0.01"; do
  echo "T$variant"  # a later key=value replaces the same key of T
  (cd "$work/tree" && PYTHONPATH="$work/tree" OMP_NUM_THREADS=1 "$repo/.venv/bin/python" -m rs_panda_grasp.evaluate "$T$variant" \
    --env PandaGraspCube --env-option "object_xy_range=[0.08,0.08]" --env-option joint_noise=0.02 --episodes 100 --seed 31337 \
    --workers 1 2>&1 | grep -E "^  (success|mean \|qddot\||torque smoothness|first lift|failures)")
done
