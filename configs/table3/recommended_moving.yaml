# Table 3 from the recommended base policy: cube on a conveyor at 100 mm/s, fine-tuned for 250k steps (the paper: 30-60 min of
# retraining), evaluated with +-2 cm jitter around the displaced spot and 2% joint noise.
#   python -m rs_panda_grasp.curriculum configs/table3/recommended_moving.yaml   (needs runs/recommended/base)
run: recommended_moving
defaults:
  env_options:
    horizon: 600
    object_xy_range: [0.02, 0.02]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}     # as the recommended fine-tuning stages (see configs/recommended.yaml)
  checkpoint_every: 60000
  eval_episodes: 30
  select: best
stages:
  - name: moving
    env: PandaGraspMovingCube
    start_from: runs/recommended/base
    timesteps: 240000
    env_options: {conveyor_speed: 0.1}
