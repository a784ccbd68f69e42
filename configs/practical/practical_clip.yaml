# Ablation of practical_anneal.yaml: SB3's clipped Gaussian (policy.squash: false) instead of the
# paper's tanh-squashed Gaussian; everything else equal. Not yet trained to the end here.
#
#   python -m rs_panda_grasp.curriculum configs/practical/practical_clip.yaml   (output: runs/practical_clip/)
run: practical_clip
defaults:
  env: PandaGraspCube
  env_options:
    horizon: 600
    reward: {lift_height: 2.0}     # added to the paper's baseline weights
  n_envs: 16
  policy: {squash: false}          # SB3's clipped Gaussian instead of the paper's tanh squash
  checkpoint_every: 250000
  eval_episodes: 10
  select: best                     # final/ = the best-evaluated checkpoint (PPO swings between them)
stages:
  - name: base
    timesteps: 3000000
    env_options: {scripted_start: 0.8}
    scripted_start_final: 0.0
  - name: redundancy
    start_from: base
    timesteps: 500000
    checkpoint_every: 100000
    env_options: {reward: {joint_limits: 1.0}}
  - name: smoothing
    start_from: redundancy
    timesteps: 500000
    checkpoint_every: 100000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0}}
  - name: obstacles
    start_from: smoothing
    env: PandaGraspObstacles
    timesteps: 500000
    checkpoint_every: 100000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0, collision: 5.0}}
