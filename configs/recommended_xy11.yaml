# The next base: configs/recommended.yaml's base stage trained on object positions in +-11 cm instead of
# +-9 cm, so that R (+-8 cm) lies inside the training distribution rather than at its edge. Only the base
# stage is trained here; the fine-tuning stages, Table 3 and one-shot have not been retrained from it yet.
#   python -m rs_panda_grasp.curriculum configs/recommended_xy11.yaml                       (runs/recommended_xy11/base)
#   python -m rs_panda_grasp.curriculum configs/recommended_xy11.yaml --seed 1 --stages base   (second seed)
# Why: the +-9 cm base's misses on the 6 cm cube sat at R's -y and -x edges, in starts the teacher lifts
# (docs/measurements.md). Measured, 200 episodes from q0, seeds 424242-424441, training seeds 0 / 1
# (selection kept the DAgger clone on both): 6 cm cube on R 96.5% / 97% (+-9 cm: 93% / 89.5%), nominal cube
# with 2% noise 98% / 99.5%, 4 cm cube 100 / 100, cylinder 94.5% / 95.5%, screwdriver 100 / 100.
# The teacher lifts 198/200 on the four objects at +-11 cm. Everything else is configs/recommended.yaml's.
run: recommended_xy11
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]     # recommended.yaml: +-9 cm (see the header)
    joint_noise: 0.02
    reward: {lift_height: 2.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
stages:
  - name: base
    timesteps: 300000
    # teacher limit_push 2.0: the script pushes joints out of the limit band (scripted.py); measured on
    # the cube on R, 40 episodes (seeds 424242+): band 17.4% -> 4.1% of steps, lifts 36/40 -> 39/40
    # Not levers (docs/measurements.md): 16 rounds instead of 8 (cube on R 92% / 84.5%), drawing the
    # 6 cm cube twice as often (93.5% / 92.5%, but the nominal cube with noise 92.5%: a wash).
    # 15 fitting epochs a round (the default): 40 did not help. Cube on R / nominal cube with 2% noise,
    # 200 episodes (seeds 424242+), training seeds 0 and 1: 15 epochs 90% 92% / 95% 94%; 40 epochs
    # 88% 90% / 90% 94% (and 10 min more per seed); one probe at 30 epochs 94% / 96% (seed 0)
    # teacher descend_funnel 4.0: on tall objects (the 6 cm cube) the hand holds its height while it is
    # off the object's axis; the teacher (200 episodes) on the nominal cube with noise 194 -> 200, the
    # cube on R 192 -> 198; the base trained with it, seeds 0 / 1: nominal cube with noise 99.5% / 98%
    # (was 95% / 94%), cube on R 93% / 89.5% (was 90% / 92%); docs/measurements.md
    pretrain: {rounds: 8, episodes_per_round: 100, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
    ppo: {gae_lambda: 0.99}        # as the fine-tuning stages: see the header
    normalize: {update: false}
