"""uvdpy: uvd for Python (the Universal Visual Decomposer service, not the UVD authors' `uvd`).

In process, no daemon:
    decompose(embeddings, min_interval=18, gamma=0.08, window=None, normalize=False,
              method="uvd") -> Decomposition(subgoals, labels, budgets)
    read_task(task_id, data_dir=None) -> Task (a stored task as NumPy arrays)
With a running uvdd, over LCM (the C++ client; no Python `lcm` module needed):
    Client(lcm_url=None, prefix="UVD_"): send_frame, send_embedding, begin_demo, finish_demo,
    follow_task, wait_goal, fetch_tasks, fetch_task_subgoals, ... (help(uvdpy.Client))
Message types (lcm-gen, encode()/decode() without the `lcm` module): uvdpy.msg.uvd.goal_t, ...,
uvdpy.msg.bot_core.image_t. Their decode() checks the fingerprint and every declared count
against the bytes first (the extension replaces lcm-gen's on import): ValueError naming the
message and the field.

The name is not `uvd`, so that the UVD authors' package (`import uvd`, get_uvd_subgoals) and
this one import side by side in one process.
"""
from . import msg
from .msg import bot_core as _bot_core, uvd as _uvd  # loads uvdpy.msg.uvd, .bot_core
from ._core import (Client, ClientError, Decomposition, Encoding, GoalMode, RewardMode, Role,
                    Task, decompose, default_data_dir, read_task)

__all__ = ["Client", "ClientError", "Decomposition", "Encoding", "GoalMode", "RewardMode", "Role",
           "Task", "decompose", "default_data_dir", "msg", "read_task"]
del _bot_core, _uvd
