# The paper's schedule (Fig. 3): base PPO 10M steps, then redundancy, smoothing, obstacles (0.5M each).
#
#   python -m rs_panda_grasp.curriculum configs/full.yaml      (output: runs/full/<stage>/)
#
# Every hyperparameter is listed under `defaults` (they equal the built-in defaults of
# rs_panda_grasp/config.py, the paper's Table 4); a stage overrides any of them. The reward mapping
# starts from the paper's baseline weights; each stage adds its penalties (Eq. 5-7) on top, and
# keeps the previous stages' ones (continual fine-tuning, each stage from the one before).
run: full
defaults:
  env: PandaGraspCube
  env_options:
    horizon: 600                 # 2.4 s at 250 Hz
    reward:                      # Eq. 1-4 (gated by phase); penalties added per stage below
      reach_distance: 0.6
      reach_velocity: 0.3
      reach_gripper_open: 0.1
      lift_distance: 1.0
      lift_velocity: 1.0
      lift_gripper_close: 0.1
      lift_contact: 0.5
      lift_success: 2.0
  algo: ppo
  seed: 0
  vec_env: dummy                 # one process: faster than subprocess workers on 2 cores
  n_envs: 16                     # measured best of 8/12/16 (bench_train)
  device: cpu
  torch_threads: 1
  normalize: {obs: true, reward: false, clip_obs: 10.0, clip_reward: 10.0}
  policy:
    pi: [64, 64]                 # policy MLP 64-64 ReLU, tanh-squashed Gaussian
    vf: [128, 128]               # value MLP 128-128 ReLU
    qf: [128, 128]               # (SAC only)
    activation: relu
    squash: true                 # false: SB3's clipped Gaussian
    log_std_init: 0.0
    ortho_init: true
  ppo:
    learning_rate: 3.0e-4
    rollout_steps: 1800          # 3 episodes across all envs -> n_steps = round(1800 / n_envs)
    n_steps: null                # set to override the per-env rollout length directly
    batch_size: 512
    n_epochs: 15                 # 15 epochs x ceil(1800 / 512) = 60 minibatch updates per rollout
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.2
    clip_range_vf: null
    normalize_advantage: true
    ent_coef: 1.0e-4
    vf_coef: 0.5
    max_grad_norm: 0.5
    target_kl: null
  checkpoint_every: 250000
  log_every: 1800
  eval_episodes: 10
stages:
  - name: base
    timesteps: 10000000
  - name: redundancy             # 5.2.1: -1 per joint within 15% of a limit
    start_from: base
    timesteps: 500000
    env_options: {reward: {joint_limits: 1.0}}
  - name: smoothing              # 5.2.2: -tanh(mean |qddot|)
    start_from: redundancy
    timesteps: 500000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0}}
  - name: obstacles              # 5.2.3: -5 on contact with the two cylinders
    start_from: smoothing
    env: PandaGraspObstacles
    timesteps: 500000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0, collision: 5.0}}
