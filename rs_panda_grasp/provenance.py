"""Where a run ran: the code's commit, the numerical libraries' versions and the CPU.

Training here is deterministic for one code version on one machine, not across machines: seed 2's
base trained with the code of 2026-12-17 and of 2026-12-22 on one machine agrees to the bit through
DAgger's first two rounds, while the run of 2026-12-17, on another machine, already differs in the
first round's fit (docs/measurements.md, "Where the seed-2 drift enters"). So each stage records the
environment it trained in (``environment.json``), a resumed stage says when it goes on in another,
and ``evaluate --json`` records the environment beside its numbers.

    python -m rs_panda_grasp.provenance [STAGE_DIR ...]   # this environment, and how it differs from each stage's

A damaged ``environment.json`` is one line naming the file and what is wrong (exit status 2), as is a run
folder given where a stage folder belongs (the line lists its stages).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from importlib import metadata
from pathlib import Path
from typing import Any

from rs_panda_grasp.files import atomic_write_json

# The distributions whose numbers enter a run: physics, the robot model, arrays, networks, RL, the
# compiled step kernels, and the optional JAX backend of SAC (setup.cfg's [sbx] extra).
PACKAGES = ("mujoco", "robosuite", "numpy", "torch", "stable-baselines3", "gymnasium", "numba", "sbx-rl", "jax", "jaxlib")
# Instruction sets that change which kernels MuJoCo, BLAS and torch pick (and so the last bits).
SIMD_FLAGS = ("sse4_2", "avx", "avx2", "fma", "avx512f", "avx512_bf16", "avx512_vnni", "amx_tile")
ENVIRONMENT_FILE = "environment.json"
# What two environments must share to compute the same numbers (the platform string and core count
# are kept as information only: a kernel update or another core count changes nothing we measured).
COMPARED = ("python", "cpu", "simd", "packages", "code")
USAGE_EXIT = 2


def _cpuinfo() -> dict[str, str]:
    """The first processor's fields of /proc/cpuinfo (Linux), else nothing."""
    fields: dict[str, str] = {}
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return fields
    for line in text.splitlines():
        if not line.strip():
            break
        key, _, value = line.partition(":")
        fields[key.strip()] = value.strip()
    return fields


def cpu_description() -> tuple[str, list[str]]:
    """The CPU's model (with family and model numbers, which tell generations apart) and its SIMD flags."""
    info = _cpuinfo()
    if not info:
        return platform.processor() or platform.machine(), []
    name = info.get("model name", platform.machine())
    if "cpu family" in info:
        name += f" (family {info['cpu family']}, model {info.get('model', '?')})"
    flags = set(info.get("flags", "").split())
    return name, [flag for flag in SIMD_FLAGS if flag in flags]


def package_versions() -> dict[str, str]:
    """The installed version of each of :data:`PACKAGES` (absent ones left out)."""
    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return versions


def _git(root: Path, *args: str) -> str | None:
    try:
        done = subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def code_version() -> dict[str, Any] | None:
    """The git commit the package was imported from, and whether its files differ from it (new files count).

    None when the package is not a tracked file of a git checkout (a wheel install, say, even one
    inside some repository's folder).
    """
    package = Path(__file__).resolve().parent
    root = _git(package, "rev-parse", "--show-toplevel")
    if root is None or _git(Path(root), "ls-files", "--error-unmatch", str(package / "__init__.py")) is None:
        return None
    commit = _git(Path(root), "rev-parse", "HEAD")
    changes = _git(Path(root), "status", "--porcelain", "--", str(package))
    return {"commit": commit, "modified": bool(changes)}


def software_environment() -> dict[str, Any]:
    """This process's environment, as JSON-ready values."""
    cpu, simd = cpu_description()
    return {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "cpu": cpu,
        "simd": simd,
        "cpu_count": os.cpu_count(),
        "packages": package_versions(),
        "code": code_version(),
    }


def _describe_code(code: dict[str, Any] | None) -> str:
    if not code:
        return "no git checkout"
    return f"{(code['commit'] or '?')[:10]}{' (modified)' if code['modified'] else ''}"


def differences(recorded: dict[str, Any], current: dict[str, Any]) -> list[str]:
    """What differs between two environments in what changes the numbers, one phrase each."""
    found = []
    for key in COMPARED:
        old, new = recorded.get(key), current.get(key)
        if old == new:
            continue
        if key == "packages":
            for name in sorted(set(old or {}) | set(new or {})):
                a, b = (old or {}).get(name, "absent"), (new or {}).get(name, "absent")
                if a != b:
                    found.append(f"{name} {a} -> {b}")
        elif key == "code":
            found.append(f"code {_describe_code(old)} -> {_describe_code(new)}")
        else:
            found.append(f"{key} {old} -> {new}")
    return found


class EnvironmentFileError(ValueError):
    """A damaged ``environment.json``: the message names the file and what is wrong, in one line."""


def read_sessions(path: Path) -> list[dict[str, Any]]:
    """The sessions of an ``environment.json``, checked: a hand-edited or truncated record is one line
    naming the file, not a JSON, type or key error from deep inside a comparison."""
    try:
        record = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError) as error:
        raise EnvironmentFileError(f"{path}: cannot be read ({error})") from None
    except json.JSONDecodeError as error:
        raise EnvironmentFileError(f"{path}: not JSON ({error})") from None
    sessions = record.get("sessions") if isinstance(record, dict) else None
    if not isinstance(sessions, list) or not sessions:
        found = f"a JSON {type(record).__name__}" if not isinstance(record, dict) else f"keys {sorted(record) or 'none'}"
        raise EnvironmentFileError(f"{path}: expected an object with a non-empty 'sessions' list, found {found}")
    for i, session in enumerate(sessions):
        if not isinstance(session, dict):
            raise EnvironmentFileError(f"{path}: sessions[{i}] is a JSON {type(session).__name__}, not an object")
        missing = [key for key in COMPARED if key not in session]
        if missing:
            raise EnvironmentFileError(f"{path}: sessions[{i}] lacks {', '.join(missing)}")
    return sessions


def stage_folder_problem(folder: Path) -> str | None:
    """Why ``folder`` holds no ``environment.json`` to compare (no folder, a run folder, an older stage), or None."""
    if not folder.is_dir():
        return "a file, not a stage folder" if folder.exists() else "no such stage folder"
    if (folder / ENVIRONMENT_FILE).is_file():
        return None
    if not (folder / "stage.yaml").is_file():
        found = [p.parent for p in [*folder.glob("*/stage.yaml"), *folder.glob("seed_*/*/stage.yaml")]]
        stages = sorted(found, key=lambda p: (len(p.parts), p))  # its own stages, then its seeds'
        if stages:
            return "a run folder, not a stage; give one of its stages: " + ", ".join(map(str, stages))
    return f"no {ENVIRONMENT_FILE} (trained before stages recorded their environment)"


def record_environment(stage_dir: Path, from_step: int) -> list[str]:
    """Append this environment to the stage's ``environment.json``; return how it differs from the first.

    One entry each time the stage trains: at its start (``from_step`` 0) and at each resume.
    """
    path = stage_dir / ENVIRONMENT_FILE
    sessions = read_sessions(path) if path.is_file() else []
    current = software_environment()
    sessions.append({"started": time.strftime("%Y-%m-%dT%H:%M:%S"), "from_step": int(from_step), **current})
    atomic_write_json(path, {"sessions": sessions}, make_parents=True)  # train_until_final may be called on a new folder
    return differences(sessions[0], current) if len(sessions) > 1 else []


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.provenance", description=__doc__.splitlines()[0])
    parser.add_argument("stages", nargs="*", type=Path, help="stage folders (runs/<run>/<stage>) whose environment.json to compare with this one")
    args = parser.parse_args(argv)
    current = software_environment()
    print(json.dumps(current, indent=2))
    status = 0
    for stage in args.stages:
        problem = stage_folder_problem(stage)
        if problem is None:
            try:
                found = differences(read_sessions(stage / ENVIRONMENT_FILE)[0], current)
            except EnvironmentFileError as error:
                print(error, file=sys.stderr)
                status = USAGE_EXIT
                continue
            print(f"{stage}: " + ("the environment it began training in" if not found else "trained in another environment: " + "; ".join(found)))
        else:
            print(f"{stage}: {problem}", file=sys.stderr)
            status = USAGE_EXIT
    return status


if __name__ == "__main__":
    sys.exit(main())
