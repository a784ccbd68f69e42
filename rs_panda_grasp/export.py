"""Export a trained policy for a robot: one file in (raw 46-dim state), the deterministic action out.

    python -m rs_panda_grasp.export CHECKPOINT -o policy.onnx     (ONNX, run with onnxruntime)
    python -m rs_panda_grasp.export CHECKPOINT -o policy.pt       (TorchScript, run with torch.jit.load)

The exported graph takes a batch of raw float32 states, shape (B, 46) in the layout of
``STATE_LAYOUT``, applies the checkpoint's observation normalisation (VecNormalize's running mean
and variance, clipped as in training), runs the actor and returns the deterministic action (B, 8)
in [-1, 1]: tanh of the Gaussian mean for the squashed policy (PPO here, SAC always), the clipped
mean for SB3's plain Gaussian. Beside it, ``<file>.json`` says what the numbers mean: the state
layout, the action's scaling (``max_joint_velocity`` rad/s per unit, finger command -1 open /
+1 closed), the policy and physics rates, the controller gains, q0, the env and its options, and
the source checkpoint. :mod:`rs_panda_grasp.deploy_check` runs such a file as the robot would.

Bad input (a checkpoint without its normaliser, an unknown suffix, an unwritable path) is one line
on stderr and exit status 2; files are written to a temporary name and moved into place, so a
failed export leaves nothing half-written.
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from torch import nn

from rs_panda_grasp.export_metadata import metadata
from rs_panda_grasp.files import atomic_file, output_file, output_problem
from rs_panda_grasp.tasks.state import OBJECT_QUAT, STATE_DIM, UPRIGHT_QUAT_XYZW, observes_object_orientation
from rs_panda_grasp.training.algorithms import uses_sbx

#: File formats by suffix.
FORMATS = {".onnx": "onnx", ".pt": "torchscript"}
#: SB3's VecNormalize default epsilon, for a module built without the loaded normaliser's own.
VECNORM_EPSILON = 1e-8
USAGE_EXIT = 2


class ExportError(Exception):
    """An export problem phrased as one line."""


class DeployablePolicy(nn.Module):
    """Raw state -> normalised -> actor -> deterministic action in [-1, 1], as one torch module."""

    def __init__(self, actor: nn.Module, mean: np.ndarray, var: np.ndarray, clip_obs: float, squash: bool,
                 sees_object_orientation: bool = True, epsilon: float = VECNORM_EPSILON) -> None:
        super().__init__()
        self.actor = actor
        self.register_buffer("obs_mean", th.as_tensor(mean, dtype=th.float32))
        self.register_buffer("obs_std", th.as_tensor(np.sqrt(var + epsilon), dtype=th.float32))
        self.register_buffer("upright_quat", th.as_tensor(UPRIGHT_QUAT_XYZW, dtype=th.float32))
        self.clip_obs = float(clip_obs)
        self.squash = bool(squash)
        #: False (trained with observe_object_orientation false): the graph feeds the upright quaternion.
        self.sees_object_orientation = bool(sees_object_orientation)

    def forward(self, state: th.Tensor) -> th.Tensor:
        if not self.sees_object_orientation:
            upright = self.upright_quat.expand(state.shape[0], -1)
            state = th.cat([state[:, : OBJECT_QUAT.start], upright, state[:, OBJECT_QUAT.stop :]], dim=1)
        x = th.clamp((state - self.obs_mean) / self.obs_std, -self.clip_obs, self.clip_obs)
        mean = self.actor(x)
        return th.tanh(mean) if self.squash else th.clamp(mean, -1.0, 1.0)


class _PPOActorMean(nn.Module):
    """The Gaussian mean of an SB3 ActorCriticPolicy (with our optional soft mean bound)."""

    def __init__(self, policy: Any) -> None:
        super().__init__()
        self.features = policy.features_extractor
        self.latent = policy.mlp_extractor.policy_net
        self.head = policy.action_net
        self.mean_bound = getattr(policy, "mean_bound", None)

    def forward(self, x: th.Tensor) -> th.Tensor:
        mean = self.head(self.latent(self.features(x)))
        if self.mean_bound is not None:
            mean = self.mean_bound * th.tanh(mean / self.mean_bound)
        return mean


class _SACActorMean(nn.Module):
    """The pre-tanh mean of an SB3 SAC actor."""

    def __init__(self, actor: Any) -> None:
        super().__init__()
        self.features = actor.features_extractor
        self.latent = actor.latent_pi
        self.head = actor.mu

    def forward(self, x: th.Tensor) -> th.Tensor:
        return self.head(self.latent(self.features(x)))


def deployable(checkpoint: str | Path) -> tuple[DeployablePolicy, dict[str, Any]]:
    """The checkpoint's policy as a :class:`DeployablePolicy` and the metadata that goes beside it."""
    from rs_panda_grasp.training.checkpoints import (
        CheckpointError,
        load_policy,
        resolve_checkpoint,
    )

    try:
        ckpt = resolve_checkpoint(checkpoint)
        model, vecnorm, stage_config = load_policy(checkpoint)
    except CheckpointError as exc:
        raise ExportError(str(exc)) from None
    if vecnorm is None:
        raise ExportError(
            f"{checkpoint}: no vecnormalize.pkl beside the model; the policy was trained on normalised "
            "observations and cannot be exported without their statistics"
        )
    algo = stage_config.get("algo")
    if uses_sbx(stage_config):
        from rs_panda_grasp.training.sac_sbx import sbx_actor_mean

        actor, squash = sbx_actor_mean(model, stage_config), True  # the flax weights copied into torch
    elif algo == "sac":
        actor, squash = _SACActorMean(model.actor), True
    else:
        from rs_panda_grasp.training.sections import squash_mode

        actor, squash = _PPOActorMean(model.policy), squash_mode(stage_config.get("policy") or {}) != "none"
    rms = vecnorm.obs_rms
    sees = observes_object_orientation(stage_config.get("env_options"))
    module = DeployablePolicy(actor, rms.mean, rms.var, vecnorm.clip_obs, squash, sees, float(vecnorm.epsilon)).eval()
    return module, metadata(ckpt.directory, stage_config, float(vecnorm.clip_obs))


def export(checkpoint: str | Path, output: str | Path) -> dict[str, Any]:
    """Write the exported policy to ``output`` (.onnx or .pt) and its metadata to ``output``.json."""
    output = Path(output)
    fmt = FORMATS.get(output.suffix)
    if fmt is None:
        raise ExportError(f"{output}: unknown suffix {output.suffix!r}; use one of {', '.join(FORMATS)}")
    problem = output_problem(output)
    if problem:
        raise ExportError(problem)
    module, meta = deployable(checkpoint)
    output.parent.mkdir(parents=True, exist_ok=True)  # as evaluate and video do; only once the checkpoint loaded
    meta["format"] = fmt
    example = th.zeros(1, STATE_DIM, dtype=th.float32)

    def write_model(tmp: Path) -> None:
        with th.no_grad():
            if fmt == "torchscript":
                th.jit.save(th.jit.trace(module, example), str(tmp))
            else:
                # the TorchScript-based exporter: the torch.export-based one needs onnxscript and
                # gives the same graph for this plain MLP
                warnings.filterwarnings("ignore", message="You are using the legacy TorchScript-based ONNX export")
                th.onnx.export(
                    module, (example,), str(tmp), input_names=["state"], output_names=["action"],
                    dynamic_axes={"state": {0: "batch"}, "action": {0: "batch"}}, opset_version=17, dynamo=False,
                )

    json_path = output.with_name(output.name + ".json")
    atomic_file(output, write_model)
    atomic_file(json_path, lambda tmp: tmp.write_text(json.dumps(meta, indent=2) + "\n"))
    return meta


class ExportedPolicy:
    """An exported file as a policy for evaluation and video (onnxruntime or torch.jit)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        fmt = FORMATS.get(self.path.suffix)
        if fmt is None:
            raise ValueError(f"{self.path}: unknown suffix {self.path.suffix!r}; exported policies end in {', '.join(FORMATS)}")
        meta_path = self.path.with_name(self.path.name + ".json")
        if not meta_path.is_file():
            raise ValueError(f"{self.path}: no {meta_path.name} beside it (written by rs_panda_grasp.export)")
        try:
            self.meta = json.loads(meta_path.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError) as error:
            raise ValueError(f"{meta_path}: not readable JSON ({error})") from None
        try:
            if fmt == "onnx":
                import onnxruntime as ort

                options = ort.SessionOptions()
                options.intra_op_num_threads = 1
                session = ort.InferenceSession(str(self.path), options, providers=["CPUExecutionProvider"])
            else:
                module = th.jit.load(str(self.path))
        except Exception as error:  # onnxruntime and torch.jit raise their own kinds for a damaged file
            first = (str(error).strip().splitlines() or [type(error).__name__])[0]
            raise ValueError(f"{self.path}: cannot be loaded as an exported {fmt} policy ({first})") from error
        if fmt == "onnx":
            self._run = lambda x: session.run(["action"], {"state": x})[0]
        else:

            def run(x: np.ndarray) -> np.ndarray:
                with th.no_grad():
                    return module(th.as_tensor(x)).numpy()

            self._run = run
        self.name = str(self.path)

    def reset(self, env: Any) -> None:
        pass

    def act_batch(self, states: np.ndarray) -> np.ndarray:
        return self._run(np.asarray(states, dtype=np.float32))

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return np.asarray(self._run(np.asarray(obs, dtype=np.float32)[None, :])[0], dtype=np.float64)

    @property
    def env_name(self) -> str | None:
        return self.meta.get("env")

    @property
    def env_options(self) -> dict:
        return dict(self.meta.get("env_options") or {})


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.export", description="Export a trained policy (ONNX or TorchScript).")
    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    parser.add_argument("checkpoint", help="stage folder, final/, checkpoints/step_N/ or model.zip")
    parser.add_argument("-o", "--output", required=True, type=output_file, help="policy.onnx or policy.pt (metadata goes to <output>.json)")
    args = parser.parse_args(argv)
    th.set_num_threads(1)
    try:
        meta = export(args.checkpoint, args.output)
    except ExportError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return USAGE_EXIT
    except OSError as exc:  # a path os.access passed (root) that the write then refused, e.g. under /proc or /sys
        print(f"error: {args.output}: cannot write there ({exc.strerror or exc})", file=sys.stderr)
        return USAGE_EXIT
    print(f"wrote {args.output} ({meta['format']}) and {args.output}.json from {meta['source_checkpoint']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
