"""Average the policy weights of several checkpoints of one PPO run (a 'model soup') into a new checkpoint folder."""
import shutil, sys
from pathlib import Path
import torch
from stable_baselines3 import PPO
import rs_panda_grasp.train  # noqa: F401  (the pickled policy class)

out, srcs = Path(sys.argv[1]), [Path(s) for s in sys.argv[2:]]
models = [PPO.load(s / "model.zip", device="cpu") for s in srcs]
sd = [m.policy.state_dict() for m in models]
avg = {k: sum(d[k].float() for d in sd) / len(sd) for k in sd[0]}
models[0].policy.load_state_dict(avg)
out.mkdir(parents=True, exist_ok=True)
models[0].save(out / "model.zip")
for extra in ("vecnormalize.pkl", "checkpoint.json"):
    if (srcs[-1] / extra).exists():
        shutil.copy(srcs[-1] / extra, out / extra)
print("averaged", [str(s) for s in srcs], "->", out)
