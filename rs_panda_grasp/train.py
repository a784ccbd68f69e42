"""Compatibility: training moved to the :mod:`rs_panda_grasp.training` package, one concern a module.

Shipped checkpoints pickle ``rs_panda_grasp.train.TanhGaussianActorCriticPolicy``, and scripts import
the names below from here; they are the same objects as in ``rs_panda_grasp.training``.
"""

from rs_panda_grasp.files import atomic_dir, atomic_write_text  # noqa: F401
from rs_panda_grasp.training.algorithms import ACTIVATIONS, ALGORITHMS  # noqa: F401
from rs_panda_grasp.training.callbacks import (  # noqa: F401
    Checkpointer,
    GracefulInterrupt,
    ProgressBar,
    ScriptedStartSchedule,
    scripted_start_probability,
)
from rs_panda_grasp.training.checkpoints import (  # noqa: F401
    Checkpoint,
    CheckpointError,
    latest_checkpoint,
    load_policy,
    resolve_checkpoint,
    save_checkpoint,
)
from rs_panda_grasp.training.divergence import (  # noqa: F401
    DivergenceGuard,
    TrainingDiverged,
    diverged,
    non_finite_parameters,
)
from rs_panda_grasp.training.envs import (  # noqa: F401
    EpisodeStats,
    configure_normalizer,
    make_env,
    make_vec_env,
)
from rs_panda_grasp.training.evaluation import evaluate_model as evaluate  # noqa: F401
from rs_panda_grasp.training.models import (  # noqa: F401
    algo_kwargs,
    build_model,
    load_weights,
    resume_model,
)
from rs_panda_grasp.training.policy import (  # noqa: F401
    TanhActions,
    TanhGaussianActorCriticPolicy,
    tanh_in_env,
)
from rs_panda_grasp.training.progress import CSV_COLUMNS, LearningCurve, trim_csv  # noqa: F401
from rs_panda_grasp.training.selection import select_best  # noqa: F401
from rs_panda_grasp.training.stage import (  # noqa: F401
    planned_timesteps,
    run_stage,
    train_until_final,
)
