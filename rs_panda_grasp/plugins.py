"""Tasks defined outside this package, found by every command line and every worker process.

Why: a ``PandaGraspEnv`` subclass registers itself with robosuite when its module is imported, but
each command line (and each forkserver worker it starts) is a fresh Python that never imports the
user's module, so ``--env MyTask`` was unknown everywhere. Two ways to name such modules, both read
when ``rs_panda_grasp`` is imported:

- an installed package declares an entry point in the group :data:`ENTRY_POINT_GROUP`, e.g. in its
  ``setup.cfg``::

      [options.entry_points]
      rs_panda_grasp.tasks =
          my_tasks = my_package.tasks

- or the environment variable :data:`MODULES_ENV` lists importable module names, comma-separated
  (``RS_PANDA_GRASP_TASKS=my_tasks python -m rs_panda_grasp.evaluate scripted --env MyTask``, with
  ``my_tasks.py`` on ``sys.path``, e.g. in the current folder). Worker processes inherit it.

A module that fails to import stops ``import rs_panda_grasp`` with one :class:`PluginError` naming
the module and where it was listed. A task module should import what it needs from
``rs_panda_grasp.tasks`` (``tasks.base.PandaGraspEnv``): the package itself is still being imported then.
"""

from __future__ import annotations

import importlib
import os
import sys
from importlib.metadata import entry_points

ENTRY_POINT_GROUP = "rs_panda_grasp.tasks"
MODULES_ENV = "RS_PANDA_GRASP_TASKS"
#: Appended to "unknown task" errors: the way to make a task of one's own known.
PLUGIN_HINT = f"; a task of your own: list its module in ${MODULES_ENV} or an entry point of {ENTRY_POINT_GROUP} (rs_panda_grasp/plugins.py)"


class PluginError(RuntimeError):
    """A listed task module could not be imported (not an ImportError: ``except ImportError`` must not hide it)."""


def listed_modules() -> list[tuple[str, str]]:
    """(module name, where it was listed) for every task module to import."""
    found = [(ep.value.split(":")[0], f"entry point {ep.name!r} of {ENTRY_POINT_GROUP}") for ep in entry_points(group=ENTRY_POINT_GROUP)]
    for name in os.environ.get(MODULES_ENV, "").split(","):
        if name.strip():
            found.append((name.strip(), f"${MODULES_ENV}"))
    return found


def load_task_plugins() -> list[str]:
    """Import every listed task module (their ``PandaGraspEnv`` subclasses then register); returns their names."""
    listed = listed_modules()
    if any(where == f"${MODULES_ENV}" for _, where in listed) and "" not in sys.path and os.getcwd() not in sys.path:
        sys.path.append(os.getcwd())  # `python -m` puts the current folder first already; a console script does not
    loaded = []
    for module, where in listed:
        try:
            importlib.import_module(module)
        except Exception as error:  # noqa: BLE001 - any failure of the user's module is reported the same way
            raise PluginError(f"task module {module!r} (from {where}) failed to import: {type(error).__name__}: {error}") from None
        loaded.append(module)
    return loaded
