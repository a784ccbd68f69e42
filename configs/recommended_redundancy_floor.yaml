# The redundancy stage at the band's floor: configs/recommended.yaml's redundancy stage with a teacher that
# also lifts with the shoulder alone (shoulder_lift) and starts its push out of the limit band at 25% of a
# joint's range (limit_margin; the recommended teacher's 22%), from each shipped base, training seeds 0 and 1.
#   python -m rs_panda_grasp.curriculum configs/recommended_redundancy_floor.yaml   (needs runs/recommended/base, seed_1/base)
# Why: with 2% joint noise the elbow starts inside its band in half the starts, and leaving it takes the
# paper's gains ~15 steps: that floor (evaluate limit_exit) is 2.5% of steps on R. The recommended stage is
# within 0.2% of it while leaving the start's band, but brings a joint back into its band in 12-13 episodes of
# 200 (any object on R): near the robot the teacher's lift bent the elbow back to its band's edge and the wrist
# came up to its own. Its teacher did so in 9 of 200; this one in 2 (docs/measurements.md, "The band's
# re-entries"). Not the chain's: the chain retrained from it kept the smoothing stage's task on seed 0 at 92%.
run: recommended_redundancy_floor
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0, joint_limits: 1.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}     # as the recommended fine-tuning stages (see configs/recommended.yaml)
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
  pretrain:
    rounds: 4
    episodes_per_round: 100
    teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.12, shoulder_lift: true, limit_margin: 0.25}
  timesteps: 240000
stages:
  - name: redundancy
    start_from: runs/recommended/base
  - name: redundancy_seed1
    start_from: runs/recommended/seed_1/base
    seed: 1
