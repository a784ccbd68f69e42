# The first 100-episode probes (2026-12-22) that led to the envelopes: the shipped seed 0 base and the plain script
# at 4% / 6% joint noise (R's positions) and at +-14 cm (2% noise), then the DAgger teacher at 4% / 6%.
cd "$(git rev-parse --show-toplevel)"
for spec in "joint_noise=0.04 object_xy_range=[0.08,0.08]" "joint_noise=0.06 object_xy_range=[0.08,0.08]" "joint_noise=0.02 object_xy_range=[0.14,0.14]"; do
  set -- $spec
  for pol in runs/recommended/base scripted; do
    OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate $pol --env PandaGraspAnyObject --env-option $1 --env-option $2 \
      --episodes 100 --seed 424242 --workers 2 > docs/results/envelope/probe_100/$(echo $pol | tr '/' '_')_$(echo "$1_$2" | tr '[],=' '____').txt 2>&1
  done
done
for n in 0.04 0.06; do
  OMP_NUM_THREADS=1 .venv/bin/python -m rs_panda_grasp.evaluate teacher:limit_push=2.0,descend_funnel=4.0 --env PandaGraspAnyObject \
    --env-option joint_noise=$n --env-option "object_xy_range=[0.08,0.08]" --episodes 100 --seed 424242 --workers 2 \
    > docs/results/envelope/probe_100/teacher_$n.txt 2>&1
done
