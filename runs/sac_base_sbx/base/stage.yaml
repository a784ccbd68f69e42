index: 0
name: base
env: PandaGraspCube
env_options:
  reward: {reach_distance: 0.6, reach_velocity: 0.3, reach_gripper_open: 0.1, lift_distance: 1.0,
    lift_velocity: 1.0, lift_gripper_close: 0.1, lift_contact: 0.5, lift_success: 2.0}
algo: sac
timesteps: 2000000
seed: 0
start_from: null
vec_env: dummy
n_envs: 4
device: cpu
torch_threads: 1
checkpoint_every: 100000
log_every: 1800
eval_episodes: 10
scripted_start_final: null
save_replay_buffer: true
select: best
showcase: false
ppo: {learning_rate: 0.0003, rollout_steps: 1800, n_steps: null, batch_size: 512,
  n_epochs: 15, gamma: 0.99, gae_lambda: 0.95, clip_range: 0.2, clip_range_vf: null,
  normalize_advantage: true, ent_coef: 0.0001, vf_coef: 0.5, max_grad_norm: 0.5, target_kl: null}
sac: {learning_rate: 0.0003, buffer_size: 100000, learning_starts: 10000, batch_size: 512,
  tau: 0.005, gamma: 0.99, train_freq: 1, gradient_steps: -1, ent_coef: auto, target_entropy: -8.0,
  target_update_interval: 1, backend: sbx}
policy:
  pi: [64, 64]
  vf: [128, 128]
  qf: [128, 128]
  activation: relu
  squash: true
  mean_bound: null
  log_std_init: 0.0
  ortho_init: true
normalize: {obs: true, reward: false, clip_obs: 10.0, clip_reward: 10.0, update: true}
pretrain:
  rounds: 0
  episodes_per_round: 100
  epochs: 15
  batch_size: 2048
  learning_rate: 0.001
  log_std: -1.5
  mean_rounds: 0
  value_epochs: 20
  workers: 1
  teacher: {}
selection:
  episodes: 100
  env: null
  env_options:
    object_xy_range: [0.02, 0.02]
