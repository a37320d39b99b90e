"""The Co-jump task as a PettingZoo ``ParallelEnv``."""

from __future__ import annotations

import os
from typing import Any, Optional, Union

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from . import _native
from ._native import (
    ACTION_DIM,
    DEFAULT_PRESET,
    METRICS,
    OBS_DIM,
    OUTCOMES,
    REWARD_TERMS,
    STATE_DIM,
    EnvError,
)

_AGENTS = ("launcher", "jumper")


def _terms(row: np.ndarray) -> dict[str, float]:
    return {name: float(v) for name, v in zip(REWARD_TERMS, row)}


class CojumpParallelEnv(ParallelEnv):
    """One Co-jump episode at a time, both robots acting together every policy step.

    * Agents ``"launcher"`` (Robot L) and ``"jumper"`` (Robot J); each observes its own 52-d
      observation (``Box(-inf, inf, (52,), float32)``) and sends a 12-d action
      (``Box(-clip, clip, (12,), float32)``, the config's ``env.action_clip``): joint targets
      ``q* = q_default + action_scale · clip(u)``. :meth:`state` is the critics' 107-d state.
    * Both agents end together: on a failure (``terminations``) or the time-out
      (``truncations``); ``agents`` is then empty until :meth:`reset`.
    * ``infos[agent]`` holds ``"reward_terms"`` (this step's 32 weighted terms, summing to
      the reward) and ``"success"``; on the last step also ``"metrics"`` (the paper's:
      success, mean / peak height difference, ``target_error`` (``None`` without touchdown),
      peak jumper height, power per robot, duration, steps; and how the jump went:
      ``outcome``, one of :data:`cojump.OUTCOMES`, and the landing offset ``landing_along`` /
      ``landing_across`` along and across the launch direction, m, ``None`` without a
      landing) and ``"episode_reward_terms"``.
    * ``seed``: episode ``k`` after ``reset(seed=s)`` is a function of ``(s, k)``; without a
      seed the env draws one from the OS once.
    * ``stage="curriculum"`` advances the curricula with this env's own counters, as in
      training; ``"final"`` plays the full task.
    """

    metadata = {"name": "cojump_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(
        self,
        config: Union[str, "os.PathLike[str]"] = DEFAULT_PRESET,
        seed: Optional[int] = None,
        backend: str = "native",
        stage: str = "curriculum",
        render_mode: Optional[str] = None,
    ):
        if render_mode is not None:
            raise EnvError(f"render_mode {render_mode!r}: cojump renders nothing (use `cojump sim`)")
        if seed is None:
            seed = int(np.random.SeedSequence().entropy) % (1 << 63)
        self._config = os.fspath(config)
        self._env = _native.VecEnv(self._config, 1, int(seed), 1, backend, stage)
        self.render_mode = None
        self.possible_agents = list(_AGENTS)
        self.agents: list[str] = []
        clip = np.float32(self._env.action_clip)
        self._obs_spaces = {
            a: spaces.Box(-np.inf, np.inf, (OBS_DIM,), np.float32) for a in _AGENTS
        }
        self._act_spaces = {a: spaces.Box(-clip, clip, (ACTION_DIM,), np.float32) for a in _AGENTS}
        self.observation_spaces = self._obs_spaces
        self.action_spaces = self._act_spaces
        self.state_space = spaces.Box(-np.inf, np.inf, (STATE_DIM,), np.float32)
        self._state = np.zeros(STATE_DIM, np.float32)
        self._actions = np.zeros((1, 2, ACTION_DIM), np.float32)

    def observation_space(self, agent: str) -> spaces.Box:
        return self._obs_spaces[agent]

    def action_space(self, agent: str) -> spaces.Box:
        return self._act_spaces[agent]

    def reset(
        self, seed: Optional[int] = None, options: Optional[dict[str, Any]] = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        obs, state = self._env.reset(None if seed is None else int(seed))
        self.agents = list(_AGENTS)
        self._state = state[0]
        return (
            {a: obs[0, k] for k, a in enumerate(_AGENTS)},
            {a: {} for a in _AGENTS},
        )

    def step(self, actions: dict[str, np.ndarray]):
        if not self.agents:
            raise EnvError("step after the episode ended: call reset() first")
        for k, a in enumerate(_AGENTS):
            if a not in actions:
                raise EnvError(f"no action for {a!r} (both robots act every step)")
            u = np.asarray(actions[a], dtype=np.float32)
            if u.shape != (ACTION_DIM,):
                raise EnvError(f"{a} action: expected shape ({ACTION_DIM},), got {u.shape}")
            self._actions[0, k] = u
        obs, state, rewards, terminated, truncated, success, terms, fin = self._env.step(
            self._actions
        )
        term, trunc = bool(terminated[0]), bool(truncated[0])
        infos = {
            a: {"reward_terms": _terms(terms[0, k]), "success": bool(success[0])}
            for k, a in enumerate(_AGENTS)
        }
        if fin is not None:
            # The native env has already started the next episode: report the finished one.
            _, final_obs, final_state, metrics, final_terms = fin
            obs, state = final_obs, final_state
            m: dict[str, Any] = {name: float(metrics[i, 0]) for i, name in enumerate(METRICS)}
            m["success"] = m["success"] == 1.0
            m["steps"] = int(m["steps"])
            m["outcome"] = OUTCOMES[int(m["outcome"])]
            for k in ("target_error", "landing_along", "landing_across"):
                if np.isnan(m[k]):
                    m[k] = None
            for k, a in enumerate(_AGENTS):
                infos[a]["metrics"] = dict(m)
                infos[a]["episode_reward_terms"] = _terms(final_terms[0, k])
            self.agents = []
        self._state = state[0]
        return (
            {a: obs[0, k] for k, a in enumerate(_AGENTS)},
            {a: float(rewards[0, k]) for k, a in enumerate(_AGENTS)},
            {a: term for a in _AGENTS},
            {a: trunc for a in _AGENTS},
            infos,
        )

    def state(self) -> np.ndarray:
        """The critics' 107-d state (Robot L's observation, Robot J's, ``p_L − p_J``)."""
        return self._state.copy()

    def render(self) -> None:
        return None

    def close(self) -> None:
        pass


def parallel_env(
    config: Union[str, "os.PathLike[str]"] = DEFAULT_PRESET,
    seed: Optional[int] = None,
    backend: str = "native",
    stage: str = "curriculum",
    render_mode: Optional[str] = None,
) -> CojumpParallelEnv:
    """The Co-jump task of ``config`` (a preset name, see :data:`cojump.PRESETS`, or a TOML
    file) as a PettingZoo ``ParallelEnv``; see :class:`CojumpParallelEnv`."""
    return CojumpParallelEnv(config, seed=seed, backend=backend, stage=stage, render_mode=render_mode)
