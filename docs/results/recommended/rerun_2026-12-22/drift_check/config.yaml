# Where the seed-2 drift enters (docs/measurements.md, "Where the seed-2 drift enters"): the base stage of
# docs/results/recommended/base_eval_mean_rounds4/config.yaml cut to DAgger's first two rounds (rounds 2,
# mean_rounds 0: both rounds are as in the 8-round run) and one PPO rollout. run.sh trains it with --seed 2
# at two commits on one machine and compares the cloned policies (checkpoints/step_0) tensor by tensor.
run: drift
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
stages:
  - name: base
    timesteps: 19200
    # teacher limit_push 2.0: the script pushes joints out of the limit band (scripted.py); measured on
    # the cube on R, 40 episodes (seeds 424242+): band 17.4% -> 4.1% of steps, lifts 36/40 -> 39/40
    # Not levers (docs/measurements.md): 16 rounds instead of 8 (cube on R 92% / 84.5%), drawing the
    # 6 cm cube twice as often (93.5% / 92.5%, but the nominal cube with noise 92.5%: a wash).
    # 15 fitting epochs a round (the default): 40 did not help. Cube on R / nominal cube with 2% noise,
    # 200 episodes (seeds 424242+), training seeds 0 and 1: 15 epochs 90% 92% / 95% 94%; 40 epochs
    # 88% 90% / 90% 94% (and 10 min more per seed); one probe at 30 epochs 94% / 96% (seed 0)
    # teacher descend_funnel 4.0: on tall objects (the 6 cm cube) the hand holds its height while it is
    # off the object's axis; the teacher (200 episodes) on the nominal cube with noise 194 -> 200, the
    # cube on R 192 -> 198; the base trained with it, seeds 0 / 1: nominal cube with noise 99.5% / 98%
    # (was 95% / 94%), cube on R 93% / 89.5% (was 90% / 92%); docs/measurements.md
    # Faster on a new run: add workers: N (DAgger's episodes in N processes; 1.42-1.44x with 2 on this
    # 2-core machine; two bases trained so lifted the 6 cm cube on R 93.5% / 88.5%, docs/measurements.md).
    # The shipped runs used 1 (the default), the one setting that reproduces their DAgger exactly.
    # Not levers here (docs/measurements.md, seventh session): 1.2M PPO steps (6 cm cube on R, seeds 0-3,
    # 195 / 194 / 185 / 189 of 200 against 190 / 189 / 199 / 196 at 300k); choosing the checkpoint on 100
    # episodes of the 6 cm cube on R (selection section): seed 0's pick lifted the nominal cube with noise 94%.
    pretrain: {rounds: 2, episodes_per_round: 100, mean_rounds: 0, workers: 2, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
    ppo: {gae_lambda: 0.99}        # as the fine-tuning stages: see the header
    normalize: {update: false}
  - name: redundancy
    start_from: base
    # DAgger first, as the obstacle stage (warm start: the policy acts, the teacher labels), with a teacher
    # that lifts to 0.12 m above rest instead of 0.18 (success is 0.1 m): the long lift straightened the
    # elbow into its band. The teacher, any object on R, 100 episodes (docs/measurements.md): band 4.1% ->
    # 2.9% (floor 2.5%), 100/100. PPO alone from the base moved the band 4.4% -> 4.2% (307k steps).
    # Budget: 5 + 400 episodes of 600 steps + 249,600 PPO steps = 493k (the issue: <= 0.5M).
    pretrain: {rounds: 4, episodes_per_round: 100, teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.12}}
    timesteps: 240000
    env_options: {reward: {joint_limits: 1.0}}
    ppo: {gae_lambda: 0.99}        # fine-tuning stages: see the header
    normalize: {update: false}
  - name: smoothing
    start_from: redundancy
    # DAgger from the smoothest teacher that still lifts (docs/measurements.md, "The smoothness-speed
    # frontier", "A lift with the shoulder alone"): braking at 2 m/s^2 onto each target, joint
    # accelerations within 4 rad/s^2, 0.25 m/s, a 3 cm approach height entered early (descent cone 0.6),
    # the two roll joints weighted down (0.1, 0.2) in the hand's least squares, and a lift at 0.2 m/s by
    # the shoulder alone that runs on towards 0.4 m (never stopping within the episode); any object on R,
    # 100 episodes: 96/100, mean |qddot| 0.297, torque smoothness 0.061. The whole arm lifting at 0.16 m/s
    # towards 0.2 m (this stage's teacher before): 95/100, 0.341, 0.062; the teacher before that: 99/100,
    # 0.444, 0.087. PPO alone from the base moved |qddot| 0.682 -> 0.669.
    # Smoothness weight 4.0 (0.5 elsewhere): from the teacher's clone PPO trades smoothness for lifts,
    # and the weight sets the rate. Any object on R, 200 episodes (seeds 424242-424441), training seeds
    # 0 / 1, mean |qddot| as a share of the base's: 2.0: 198/200 47.9%, 195/200 50.2%; 4.0: 195/200
    # 46.3%, 193/200 47.6%; the clone itself (seed 0, 100 episodes): 88/100, 45%. From the previous
    # teacher's clone (100 episodes): 0.5: 98/100 0.361, 97/100 0.380; 2.0: 100/100 0.349, 96/100 0.362;
    # 4.0 (seed 0): 92/100 0.346; 8.0 (seed 0, last weights): 86/100 0.360 (docs/measurements.md).
    pretrain:
      rounds: 4
      episodes_per_round: 100
      teacher:
        {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.4, approach_height: 0.03, descend_cone: 0.6, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 4.0, lift_speed: 0.2, upper_arm_roll_weight: 0.1, forearm_roll_weight: 0.2, shoulder_lift: true}
    timesteps: 240000
    env_options: {reward: {joint_limits: 1.0, smoothness: 4.0}}
    ppo: {gae_lambda: 0.99}
    normalize: {update: false}
  - name: obstacles
    start_from: smoothing
    env: PandaGraspObstacles
    # DAgger on the obstacle scene first (training/pretrain.py, warm start: the policy acts, the teacher
    # labels): PPO alone from the previous base left 5/100 episodes with a collision (target 0 in 200);
    # the teacher, which comes straight down on the object, lifts 40/40 there with none (seeds 424242+),
    # the previous smoothing stage's teacher too (40/40, none, mean |qddot| 0.439): this stage keeps it,
    # since the obstacles call for the straight descent from 5 cm.
    # Budget: 5 + 400 episodes of 600 steps + 249,600 PPO steps = 493k (the issue: <= 0.5M).
    pretrain:
      rounds: 4
      episodes_per_round: 100
      teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.13, approach_height: 0.05, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 6.0}
    timesteps: 240000
    env_options: {object_xy_range: [0.0, 0.0], reward: {joint_limits: 1.0, smoothness: 0.5, collision: 5.0}}
    ppo: {gae_lambda: 0.99}
    normalize: {update: false}
