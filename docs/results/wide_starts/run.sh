# The wide-starts bases (configs/recommended_wide_starts.yaml: base and blind_primitives, seeds 0 and 1) on the
# issue-8 rows: the 6 cm cube on R and the nominal cube with 2% joint noise, 200 episodes each, seeds 424242+.
# Any object on R, and 4-8% joint noise: docs/results/envelope/run.sh. Run from the repository root.
set -e
out=docs/results/wide_starts
for run in base seed_1/base blind_primitives seed_1/blind_primitives; do
  case $run in base) tag=s0;; seed_1/base) tag=s1;; blind_primitives) tag=bp_s0;; *) tag=bp_s1;; esac
  OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate runs/recommended_wide_starts/$run --env PandaGraspCube \
    --env-option "object_xy_range=[0.08,0.08]" --env-option joint_noise=0.02 --episodes 200 --seed 424242 --workers 1 \
    --json $out/${tag}_cube_R.json > $out/${tag}_cube_R.txt
  OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate runs/recommended_wide_starts/$run --env PandaGraspCube \
    --env-option joint_noise=0.02 --episodes 200 --seed 424242 --workers 1 \
    --json $out/${tag}_cube_nominal_noise.json > $out/${tag}_cube_nominal_noise.txt
done
