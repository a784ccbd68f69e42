# The quick start: a policy that learns to grasp and lift in a few minutes on a laptop's CPU.
#
#   python -m rs_panda_grasp.curriculum configs/quick.yaml     (output: runs/quick/base/)
#
# The recommended recipe (configs/recommended.yaml) cut to one short stage on the nominal cube,
# placed anywhere in +-4 cm with 2% joint noise: the untrained policy is measured first (it lifts
# nothing), then the actor is cloned from the scripted grasp by DAgger (5 rounds of 20 episodes,
# the lift rate of each round printed), then PPO fine-tunes it for 20k steps. At the end:
# eval.json (20 deterministic episodes on unseen seeds), curve.png (success from the untrained
# policy through every round to the final evaluation) and video.mp4 (one evaluation episode).
# The whole pipeline of every stage of the paper's curriculum: configs/smoke.yaml.
run: quick
defaults:
  env: PandaGraspCube
  env_options:
    horizon: 600
    object_xy_range: [0.04, 0.04]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
  n_envs: 8
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.03}
  checkpoint_every: 20000
  eval_episodes: 20
stages:
  - name: base
    timesteps: 20000
    pretrain: {rounds: 5, episodes_per_round: 20}
    showcase: true
