# Table 3 from the base of docs/results/blind_cube2/config.yaml (blind to the object's orientation, the 6 cm cube
# drawn twice), as configs/table3/recommended_*.yaml adapt the shipped base: +10 cm, +20 cm and the cube on a
# conveyor at 100 mm/s, each 3 DAgger rounds of 60 episodes then 120k PPO steps (<= 250k env steps), trained blind as
# its base, evaluated with +-2 cm jitter around the displaced spot and 2% joint noise.
#   python -m rs_panda_grasp.curriculum docs/results/blind_cube2/table3_seed1.yaml   (needs runs/recommended_blind_cube2/seed_1/base)
#   the same as docs/results/blind_cube2/table3.yaml from training seed 1's base
run: recommended_blind_cube2_table3_seed1
defaults:
  env_options:
    horizon: 600
    object_xy_range: [0.02, 0.02]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
    observe_object_orientation: false
  n_envs: 16
  seed: 1
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}     # as the recommended fine-tuning stages (see configs/recommended.yaml)
  checkpoint_every: 60000
  eval_episodes: 30
  select: best
  pretrain: {rounds: 3, episodes_per_round: 60, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
  timesteps: 120000
stages:
  - name: offset10
    env: PandaGraspCube
    start_from: runs/recommended_blind_cube2/seed_1/base
    env_options: {object_offset: [0.0, 0.10]}
  - name: offset20
    env: PandaGraspCube
    start_from: runs/recommended_blind_cube2/seed_1/base
    env_options: {object_offset: [0.0, 0.20]}
  - name: moving
    env: PandaGraspMovingCube
    start_from: runs/recommended_blind_cube2/seed_1/base
    env_options: {conveyor_speed: 0.1}
