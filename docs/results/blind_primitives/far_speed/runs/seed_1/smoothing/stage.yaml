index: 2
name: smoothing
env: PandaGraspPrimitives
env_options:
  horizon: 600
  object_xy_range: [0.11, 0.11]
  joint_noise: 0.02
  reward: {reach_distance: 0.6, reach_velocity: 0.3, reach_gripper_open: 0.1, lift_distance: 1.0,
    lift_velocity: 1.0, lift_gripper_close: 0.1, lift_contact: 0.5, lift_success: 2.0,
    lift_height: 2.0, joint_limits: 1.0, smoothness: 3.0}
  observe_object_orientation: false
  objects: [cube, cube, small_cube, cylinder, screwdriver, tall_box, thin_cylinder,
    bar]
algo: ppo
timesteps: 240000
seed: 1
start_from: redundancy
vec_env: dummy
n_envs: 16
device: cpu
torch_threads: 1
checkpoint_every: 100000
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
  rounds: 4
  episodes_per_round: 100
  epochs: 15
  batch_size: 2048
  learning_rate: 0.001
  log_std: -1.5
  mean_rounds: 0
  revisit_failures: 0
  value_epochs: 20
  critic_updates: 0
  workers: 1
  teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.4, approach_height: 0.03,
    descend_cone: 0.6, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 4.0,
    lift_speed: 0.2, upper_arm_roll_weight: 0.1, forearm_roll_weight: 0.2, shoulder_lift: true,
    far_speed_gain: 1.5}
selection:
  episodes: null
  env: null
  env_options: {}
