"""A quiet console: robosuite's start-up notes and per-env controller messages stay out of our commands.

robosuite prints, at import, that there is no private macro file, no robosuite_models and no mink
IK (harmless for a Panda task, docs/facts.md), and "Loading controller configuration" at every env it
builds (four times per training stage). :func:`quiet_robosuite` filters exactly those messages
from robosuite's logger, before robosuite is imported; every other robosuite warning, MuJoCo's own
warnings (instability) and ours still show. Nothing is filtered when the user asks to see it:
``--verbose`` on a command line, ``RS_PANDA_GRASP_VERBOSE=1``, or a robosuite private macro file
(the user configured robosuite's logging).
"""

from __future__ import annotations

import importlib.util
import logging
import os
import sys
from pathlib import Path

#: robosuite's logger (robosuite.utils.log_utils.DefaultLogger).
ROBOSUITE_LOGGER = "robosuite_logs"
#: The messages filtered, by their text.
ROBOSUITE_NOISE = (
    "No private macro file found",
    "It is recommended to use a private macro file",
    "To setup, run:",
    "Could not import robosuite_models",
    "Could not load the mink-based whole-body IK",
    "Loading controller configuration from",
)
VERBOSE_ENV = "RS_PANDA_GRASP_VERBOSE"


class RobosuiteNoiseFilter(logging.Filter):
    """Drops robosuite's start-up notes and controller-loading lines; passes everything else."""

    def filter(self, record: logging.LogRecord) -> bool:
        message = record.getMessage()
        return not any(noise in message for noise in ROBOSUITE_NOISE)


def verbose_requested(argv: list[str] | None = None) -> bool:
    """Whether the user asked for robosuite's messages (flag, environment, or a private macro file)."""
    argv = sys.argv[1:] if argv is None else argv
    if "--verbose" in argv:
        os.environ[VERBOSE_ENV] = "1"  # worker processes (evaluation, SubprocVecEnv) inherit the choice
        return True
    if os.environ.get(VERBOSE_ENV, "").lower() in ("1", "true", "yes"):
        return True
    spec = importlib.util.find_spec("robosuite")  # finds the package without importing it
    if spec is not None and spec.origin:
        return (Path(spec.origin).parent / "macros_private.py").is_file()
    return False


def quiet_robosuite(argv: list[str] | None = None) -> bool:
    """Install the filter on robosuite's logger unless verbose output was asked for; True if installed."""
    logger = logging.getLogger(ROBOSUITE_LOGGER)
    if verbose_requested(argv):
        return False
    if not any(isinstance(f, RobosuiteNoiseFilter) for f in logger.filters):
        logger.addFilter(RobosuiteNoiseFilter())
    return True
