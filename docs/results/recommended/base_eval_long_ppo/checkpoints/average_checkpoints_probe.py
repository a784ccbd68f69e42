"""Probe: average the policy weights of several PPO checkpoints of one run (SWA-style)."""
import io, json, shutil, sys, zipfile, pathlib, torch
out = pathlib.Path(sys.argv[1]); srcs = [pathlib.Path(p) for p in sys.argv[2:]]
dicts = [torch.load(io.BytesIO(zipfile.ZipFile(s / "model.zip").read("policy.pth")), map_location="cpu") for s in srcs]
avg = {k: (sum(d[k].double() for d in dicts) / len(dicts)).to(dicts[0][k].dtype) if dicts[0][k].is_floating_point() else dicts[-1][k] for k in dicts[0]}
out.mkdir(parents=True, exist_ok=True)
for f in ("vecnormalize.pkl", "checkpoint.json"):
    shutil.copy(srcs[-1] / f, out / f)
with zipfile.ZipFile(srcs[-1] / "model.zip") as zin, zipfile.ZipFile(out / "model.zip", "w", zipfile.ZIP_DEFLATED) as zout:
    for item in zin.infolist():
        data = zin.read(item.filename)
        if item.filename == "policy.pth":
            buf = io.BytesIO(); torch.save(avg, buf); data = buf.getvalue()
        zout.writestr(item, data)
print("averaged", len(srcs), "->", out)
