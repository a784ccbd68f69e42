"""Record of docs/measurements.md "SAC from demonstrations": run from the repository root after
`python -m rs_panda_grasp.curriculum docs/results/sac_demonstrations/config.yaml --runs-dir /tmp/sac_runs`
has written its step_0 (the clone, with its replay buffer)."""
import sys, numpy as np, time
from rs_panda_grasp.training.config import load_config
from rs_panda_grasp.training.envs import make_vec_env
from rs_panda_grasp.training.models import resume_model
from rs_panda_grasp.training.checkpoints import resolve_checkpoint
from rs_panda_grasp.training.dagger_episodes import Normalizer
from rs_panda_grasp.gym_env import GraspGymEnv, split_options
from pathlib import Path
from stable_baselines3.common.logger import Logger
cfg = load_config('docs/results/sac_demonstrations/config.yaml'); stage = cfg.stages[0]
venv = make_vec_env(stage)
ckpt = resolve_checkpoint(Path('/tmp/sac_runs/sac_recommended/base/checkpoints/step_0'))
model, vecnorm = resume_model(stage, venv, ckpt)
print('buffer', model.replay_buffer.size(), 'ent', model.ent_coef_state.params if hasattr(model,'ent_coef_state') else None)
opts,_ = split_options(stage.settings.env_options); opts['object_xy_range']=[0.08,0.08]
env = GraspGymEnv(task=stage.settings.env, **opts)
def run(det, n=4):
    s=0; norm=Normalizer.of(vecnorm)
    for i in range(n):
        obs,_=env.reset(seed=5000+i); ok=False
        for t in range(600):
            a,_=model.predict(norm(obs[None].astype(np.float32)), deterministic=det)
            obs,r,te,tr,info=env.step(a.reshape(-1)); ok|=info['success']
        s+=ok
    return s
print('det', run(True), 'sampled', run(False))
model.set_logger(Logger(None, [])); lr=float(sys.argv[2]); model.lr_schedule=lambda _: lr; model.initial_qf_learning_rate=3e-4
for k in range(int(sys.argv[1])):
    model.train(gradient_steps=1, batch_size=512)
    if k % 100 == 99:
        lv = model.logger.name_to_value
        print(k+1, {x: round(float(v),3) for x,v in lv.items()}, 'det', run(True, 2), flush=True)
