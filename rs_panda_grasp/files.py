"""Atomic output: a file or folder is either complete or absent, never half written.

Everything is written under a temporary name in the same folder (so the rename stays on one file
system) and moved into place with ``os.replace``. This is the one place that does it: checkpoints,
stage files, JSON results, exported policies, videos and reports all come through here. A stage folder
being written is also locked (:func:`folder_lock`): a second process writing it would delete the first's
temporary files as leftovers.
"""

from __future__ import annotations

import argparse
import contextlib
import fcntl
import json
import os
import shutil
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any


def output_problem(path: str | Path, folder: bool = False) -> str | None:
    """Why ``path`` cannot be written as a file (``folder``: made as a folder), or None. Missing parent folders
    are fine (they are made when written)."""
    path = Path(path)
    if path.exists() and path.is_dir() != folder:
        return f"{path} is {'a file, not a folder' if folder else 'a folder, not a file'}"
    parent = path if path.exists() and folder else path.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        return f"{path}: {parent} is a file, not a folder"
    if not os.access(parent, os.W_OK | os.X_OK):
        return f"{path}: {parent} is not writable"
    try:  # os.access lets root through where writing then fails (/proc, /sys, a read-only mount): try it
        with tempfile.TemporaryFile(dir=parent):
            pass
    except OSError as error:
        return f"{path}: cannot create files in {parent} ({error.strerror or error})"
    return None


def output_file(value: str) -> str:
    """argparse ``type`` of an output file: a name that cannot be written is refused before any work (exit 2)."""
    problem = output_problem(value)
    if problem:
        raise argparse.ArgumentTypeError(problem)
    return value


#: What a stage or checkpoint folder holds of its own (training/stage.py, training/checkpoints.py): a command's
#: result file must never replace one of them.
STAGE_RECORDS = ("eval.json", "selection.json", "stage.yaml", "checkpoint.json", "progress.csv", "environment.json",
                 "pretrain.json", "DONE", "model.zip", "vecnormalize.pkl", "replay_buffer.pkl")


def result_file(suffix: str) -> Callable[[str], str]:
    """argparse ``type`` of a result file (``--json``, ``--trace``): writable, ending in ``suffix``, and neither one of
    a stage's own records nor inside a checkpoint folder (an evaluation once replaced a stage's weights so)."""

    def check(value: str) -> str:
        path = Path(value)
        problem = output_problem(path)
        in_stage = (path.parent / "stage.yaml").is_file() or (path.parent / "model.zip").is_file()
        if problem is None and path.suffix.lower() != suffix:
            problem = f"{value}: must end in {suffix}"
        elif problem is None and path.name in STAGE_RECORDS and in_stage:
            problem = f"{value}: one of the stage's own records; write the result beside it under another name"
        elif problem is None and (path.parent / "model.zip").is_file():
            problem = f"{value}: inside a checkpoint folder ({path.parent}); write the result elsewhere"
        if problem:
            raise argparse.ArgumentTypeError(problem)
        return value

    return check


def output_folder(value: str) -> Path:
    """argparse ``type`` of an output folder (made if missing), refused as :func:`output_file` is."""
    problem = output_problem(value, folder=True)
    if problem:
        raise argparse.ArgumentTypeError(problem)
    return Path(value)


def atomic_file(path: str | Path, write: Callable[[Path], Any]) -> None:
    """``write(tmp)`` to a temporary file beside ``path`` (same suffix), then rename it over ``path``.

    The temporary file gets the permissions a plain ``open`` would give (not ``mkstemp``'s 0600).
    """
    path = Path(path)
    fd, tmp_name = tempfile.mkstemp(prefix=f".tmp-{path.stem}.", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        write(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def atomic_write_text(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically."""
    atomic_file(path, lambda tmp: tmp.write_text(text))


def atomic_write_npz(path: str | Path, arrays: dict[str, Any]) -> None:
    """``np.savez`` to ``path`` (parent folders made), whole or not at all."""
    import numpy as np

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    atomic_file(path, lambda tmp: np.savez(tmp, **arrays))


def atomic_write_json(path: str | Path, data: Any, make_parents: bool = False) -> None:
    """Write ``data`` as indented JSON (one trailing newline) to ``path`` atomically."""
    path = Path(path)
    if make_parents:
        path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, json.dumps(data, indent=2) + "\n")


def atomic_dir(path: Path, fill: Callable[[Path], None]) -> None:
    """Let ``fill`` write a folder under a temporary name, then rename it to ``path`` (must not exist)."""
    if path.exists():
        raise FileExistsError(f"{path} exists; finished output is never overwritten")
    tmp = path.with_name(f".tmp-{path.name}-{os.getpid()}")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    fill(tmp)
    os.replace(tmp, path)


def remove_leftovers(*folders: Path) -> None:
    """Delete temporary files and folders (``.tmp-*``) that a killed writer left in ``folders``."""
    for folder in folders:
        for leftover in folder.glob(".tmp-*"):
            shutil.rmtree(leftover) if leftover.is_dir() else leftover.unlink()


#: The lock file a folder being written holds (removed when its writer is done).
LOCK_NAME = ".lock"


class FolderBusy(RuntimeError):
    """Another live process holds the folder's lock."""


@contextlib.contextmanager
def folder_lock(folder: Path) -> Iterator[None]:
    """Hold an existing ``folder``'s lock while the block runs; :class:`FolderBusy` if another process holds it.

    An advisory ``flock``, which the kernel drops when its holder dies: a killed run leaves no stale lock.
    """
    path = folder / LOCK_NAME
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.read(fd, 32).decode(errors="replace").strip() or "unknown"
            os.close(fd)
            raise FolderBusy(f"{folder} is being written by another process (pid {holder}); wait for it or stop it") from None
        try:  # the holder before us may have removed the file after we opened it: lock the file at the path
            if os.fstat(fd).st_ino == os.stat(path).st_ino:
                break
        except FileNotFoundError:
            pass
        os.close(fd)
    try:
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        yield
    finally:
        path.unlink(missing_ok=True)
        os.close(fd)
