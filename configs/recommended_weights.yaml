# Penalty weights, measured: each fine-tuning objective from the recommended base at weights around the
# one configs/recommended.yaml uses, 150k PPO steps each (half a fine-tuning stage), same settings as
# its fine-tuning stages. The learning curves (progress.csv: success and each reward term per rollout)
# are what the README's choice of weights rests on.
#   python -m rs_panda_grasp.curriculum configs/recommended_weights.yaml   (output: runs/recommended_weights/)
run: recommended_weights
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}
  start_from: runs/recommended/base
  timesteps: 150000
  checkpoint_every: 50000
  eval_episodes: 30
  select: last
stages:
  - name: joint_limits_0p25
    env_options: {reward: {lift_height: 2.0, joint_limits: 0.25}}
  - name: joint_limits_4
    env_options: {reward: {lift_height: 2.0, joint_limits: 4.0}}
  - name: smoothness_2
    env_options: {reward: {lift_height: 2.0, smoothness: 2.0}}
  - name: smoothness_8
    env_options: {reward: {lift_height: 2.0, smoothness: 8.0}}
  - name: collision_20
    env: PandaGraspObstacles
    env_options: {object_xy_range: [0.0, 0.0], reward: {lift_height: 2.0, collision: 20.0}}
