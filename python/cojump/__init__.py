"""cojump: two quadrupeds learning to jump together, from Python.

The physics, the Co-jump task (observations, the paper's 29 reward terms and one opt-in term,
phases, success, domain randomisation, metrics) and the curricula run in Rust; this package
exposes them as

* :func:`parallel_env` — a PettingZoo ``ParallelEnv`` with agents ``"launcher"`` (Robot L)
  and ``"jumper"`` (Robot J), one episode at a time;
* :class:`VecEnv` — ``num_envs`` envs stepped in parallel on Rust threads with the GIL
  released, batched numpy in and out (gymnasium vector conventions, same-step autoreset);
* :func:`load_policy` — an exported ``.cjpol`` actor (``cojump export``) as a numpy function,
  with :meth:`Policy.to_onnx`;
* :func:`task` and :func:`export` — ``cojump task`` and ``cojump export`` as functions.

Every error is a :class:`CojumpError` (:class:`ConfigError`, :class:`EnvError`,
:class:`PolicyError`) whose message is the one the ``cojump`` CLI prints.
"""

from __future__ import annotations

import json
import os
from typing import Any, Union

from . import _native
from ._native import (
    ACTION_DIM,
    DEFAULT_PRESET,
    METRICS,
    OBS_DIM,
    OUTCOMES,
    PRESETS,
    REWARD_TERMS,
    STATE_DIM,
    CojumpError,
    ConfigError,
    EnvError,
    PolicyError,
)
from ._parallel import CojumpParallelEnv, parallel_env
from ._policy import Policy, load_policy
from ._vec_env import VecEnv

#: The two agents, in the order of every ``[.., 2, ..]`` axis.
AGENTS = ("launcher", "jumper")

PathLike = Union[str, "os.PathLike[str]"]


def task(config: PathLike = DEFAULT_PRESET, toml: bool = False) -> Union[dict[str, Any], str]:
    """``cojump task --config CONFIG``: sizes, layouts, reward terms and weights, curricula and
    randomisation of a config (a preset name or a TOML file) as a dict; with ``toml=True`` the
    fully resolved config as TOML text (``--toml``)."""
    text = _native.task(os.fspath(config), toml)
    return text if toml else json.loads(text)


def export(checkpoint: PathLike, out: PathLike, onnx: bool = False) -> dict[str, Any]:
    """``cojump export --checkpoint DIR --out OUT [--onnx]``: writes a run's actors
    (``launcher.cjpol``, ``jumper.cjpol``; with ``onnx`` also ``launcher.onnx``,
    ``jumper.onnx``), ``policy.json`` and ``config.toml``; returns ``{"files": [...]}``."""
    return json.loads(_native.export(os.fspath(checkpoint), os.fspath(out), onnx))


__all__ = [
    "ACTION_DIM",
    "AGENTS",
    "DEFAULT_PRESET",
    "METRICS",
    "OBS_DIM",
    "OUTCOMES",
    "PRESETS",
    "REWARD_TERMS",
    "STATE_DIM",
    "CojumpError",
    "CojumpParallelEnv",
    "ConfigError",
    "EnvError",
    "Policy",
    "PolicyError",
    "VecEnv",
    "export",
    "load_policy",
    "parallel_env",
    "task",
]
