# A base that holds over starts 2.5x as scattered as the paper's: configs/recommended.yaml's base stage trained with
# joint_noise 0.05 instead of 0.02 (each joint uniform within +-5% of its range around q0), everything else the same.
#   python -m rs_panda_grasp.curriculum configs/recommended_wide_starts.yaml [--seed 1]
# output: runs/recommended_wide_starts/{base,blind_primitives}/ (results: docs/generalisation.md "How far the policy holds")
# Why: along the start's joint noise the shipped seed 0 base falls to 92/100 at 4% and 82/100 at 6% (any object
# on R's positions, seeds 424242+), below the teacher it was cloned from (98/100 and 91/100 on the same episodes);
# along the object's position it holds (96/100 at +-14 cm, trained on +-11 cm). Measured with
#   python -m rs_panda_grasp.envelope runs/recommended/base --env PandaGraspAnyObject
#       --env-option "object_xy_range=[0.08,0.08]" --axis joint_noise 0.02 0.04 0.06 0.08
# Stages (independent, each from scratch):
#   base              configs/recommended.yaml's base at 5% joint noise;
#   blind_primitives  configs/recommended_blind_primitives.yaml's base (blind to the object's orientation, three
#                     primitives beside Table 1, the 6 cm cube drawn twice as often) at 5% joint noise: at 4-8% the
#                     6 cm cube is where the base above falls furthest below the teacher (46/60 against 55/60 at 6%).
run: recommended_wide_starts
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.05
    reward: {lift_height: 2.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
stages:
  - name: base
    timesteps: 300000
    pretrain: {rounds: 8, episodes_per_round: 100, mean_rounds: 4, workers: 2, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
  - name: blind_primitives
    env: PandaGraspPrimitives
    env_options:
      observe_object_orientation: false
      objects: [cube, cube, small_cube, cylinder, screwdriver, tall_box, thin_cylinder, bar]
    timesteps: 300000
    pretrain: {rounds: 8, episodes_per_round: 100, mean_rounds: 4, workers: 2, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
