# Every envelope of the README's "How far the policy holds" (2026-12-22), 200 episodes a point, seeds 424242-424441.
# Run from the repository root; each command reuses the points already under its --out (so the shared point files of
# the runs below are computed once) and rewrites envelope.md / envelope.png with the policies it names.
set -e
py=".venv/bin/python -m rs_panda_grasp.envelope"
export OMP_NUM_THREADS=1
# start noise, any Table 1 object on R's positions: shipped bases, the wide-starts bases, the blind-primitives bases
# (2%, and 5% in training), the teacher DAgger clones them from
$py runs/recommended/base runs/recommended/seed_1/base runs/recommended_wide_starts/base runs/recommended_wide_starts/seed_1/base \
  runs/recommended_blind_primitives/base runs/recommended_blind_primitives/seed_1/base \
  runs/recommended_wide_starts/blind_primitives runs/recommended_wide_starts/seed_1/blind_primitives \
  teacher:limit_push=2.0,descend_funnel=4.0 --env PandaGraspAnyObject --env-option "object_xy_range=[0.08,0.08]" \
  --axis joint_noise 0.02 0.04 0.06 0.08 --episodes 200 --out docs/results/envelope/joint_noise
# the chain's last stage along the start noise (its 0.02 points are stress's none.json runs: the same evaluation)
$py runs/recommended/obstacles runs/recommended/seed_1/obstacles --env PandaGraspAnyObject \
  --env-option "object_xy_range=[0.08,0.08]" --axis joint_noise 0.02 0.04 0.06 0.08 --episodes 200 \
  --out docs/results/envelope/joint_noise_chain
# the object's position, 2% start noise (the [0.08,0.08] points are the joint_noise=0.02 ones: the same evaluation)
$py runs/recommended/base runs/recommended/seed_1/base teacher:limit_push=2.0,descend_funnel=4.0 --env PandaGraspAnyObject \
  --env-option joint_noise=0.02 --axis object_xy_range "[0.08,0.08]" "[0.12,0.12]" "[0.16,0.16]" --episodes 200 \
  --out docs/results/envelope/object_xy_range
# the grasp's friction, the chain's last stage on R (the 1.0 and 0.1 points are stress's none and friction_x0.1 runs)
$py runs/recommended/obstacles runs/recommended/seed_1/obstacles --env PandaGraspAnyObject \
  --env-option "object_xy_range=[0.08,0.08]" --env-option joint_noise=0.02 --axis grasp_friction_scale 1.0 0.5 0.3 0.2 0.1 \
  --episodes 200 --out docs/results/envelope/grasp_friction_scale
