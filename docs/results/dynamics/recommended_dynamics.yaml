# The smoothing stage trained for an unknown grasp friction and object mass: configs/recommended_friction.yaml
# (the recommended smoothing stage, the friction drawn log-uniformly in [0.1, 1] every episode, the teacher's
# funnel ceiling) plus every object's mass and inertia scaled by a factor drawn log-uniformly in [0.5, 4]
# (task option object_mass_range), from each shipped redundancy stage, training seeds 0 and 1.
#   python -m rs_panda_grasp.curriculum docs/results/dynamics/recommended_dynamics.yaml   (needs
#   runs/recommended/redundancy, runs/recommended/seed_1/redundancy; output runs/recommended_dynamics/, not shipped)
# A record, not a recommendation: measured against the friction-trained stages (docs/results/dynamics/, the
# README's "Training for the mass too") it did not recover four times the mass (184 / 173 of 200 against
# 181 / 174; shipped 189 / 186), nor lift more in a cell that draws both (185 / 184 against 188 / 184), and
# seed 0 lost 9 at the model's friction (187): its policies are not shipped.
# Why: the friction-trained stage lifts a tenth of the friction far better than the shipped one (166 / 178 of
# 200 against 153 / 135) but four times the mass worse (181 / 174 against 189 / 186): it learned slippery
# grasps on objects of the model's weight only. A real cell's objects are neither the model's friction nor
# its mass.
# Everything else is recommended_friction.yaml's: the teacher, weights, budget (493k env steps), selection.
run: recommended_dynamics
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    grasp_friction_range: [0.1, 1.0]
    object_mass_range: [0.5, 4.0]
    reward: {lift_height: 2.0, joint_limits: 1.0, smoothness: 3.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}     # as the recommended fine-tuning stages (see configs/recommended.yaml)
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
  pretrain: {rounds: 4, episodes_per_round: 100}
  timesteps: 240000
stages:
  - name: smoothing
    start_from: runs/recommended/redundancy
    pretrain:
      teacher: &smoothing_teacher
        {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.4, approach_height: 0.03, descend_cone: 0.6, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 4.0, lift_speed: 0.2, upper_arm_roll_weight: 0.1, forearm_roll_weight: 0.2, shoulder_lift: true, funnel_ceiling: 0.04}
  - name: smoothing_seed1
    start_from: runs/recommended/seed_1/redundancy
    seed: 1
    pretrain: {teacher: *smoothing_teacher}
