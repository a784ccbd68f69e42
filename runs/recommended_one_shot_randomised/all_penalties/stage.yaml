index: 0
name: all_penalties
env: PandaGraspAnyObjectObstacles
env_options:
  horizon: 600
  joint_noise: 0.02
  object_xy_range: [0.11, 0.11]
  objects: [cube, cube, cube, small_cube, cylinder, screwdriver]
  obstacle_probability: 0.75
  reward: {reach_distance: 0.6, reach_velocity: 0.3, reach_gripper_open: 0.1, lift_distance: 1.0,
    lift_velocity: 1.0, lift_gripper_close: 0.1, lift_contact: 0.5, lift_success: 2.0,
    lift_height: 2.0, joint_limits: 1.0, smoothness: 0.5, collision: 5.0}
algo: ppo
timesteps: 1785600
seed: 0
start_from: null
vec_env: dummy
n_envs: 16
device: cpu
torch_threads: 1
checkpoint_every: 300000
log_every: 1800
eval_episodes: 30
scripted_start_final: null
save_replay_buffer: true
select: best
showcase: false
ppo: {learning_rate: 0.0001, learning_rate_final: null, rollout_steps: 19200, n_steps: null,
  batch_size: 2400, n_epochs: 5, gamma: 0.99, gae_lambda: 0.99, clip_range: 0.2, clip_range_vf: null,
  normalize_advantage: true, ent_coef: 0.0, vf_coef: 0.5, max_grad_norm: 0.5, target_kl: 0.02}
sac: {learning_rate: 0.0003, buffer_size: 100000, learning_starts: 10000, batch_size: 512,
  tau: 0.005, gamma: 0.99, train_freq: 1, gradient_steps: -1, ent_coef: auto, target_entropy: -8.0,
  target_update_interval: 1, backend: sb3}
policy:
  pi: [256, 256]
  vf: [256, 256]
  qf: [128, 128]
  activation: relu
  squash: env
  mean_bound: null
  log_std_init: -1.5
  ortho_init: true
normalize: {obs: true, reward: false, clip_obs: 10.0, clip_reward: 10.0, update: false}
pretrain:
  rounds: 8
  episodes_per_round: 100
  epochs: 15
  batch_size: 2048
  learning_rate: 0.001
  log_std: -1.5
  mean_rounds: 4
  revisit_failures: 0
  value_epochs: 20
  critic_updates: 0
  workers: 2
  teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.13, approach_height: 0.05,
    max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 6.0}
selection:
  episodes: 100
  env: null
  env_options:
    objects: [cube, small_cube, cylinder, screwdriver]
    object_xy_range: [0.08, 0.08]
    obstacle_probability: 1.0
