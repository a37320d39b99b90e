"""cojump.parallel_env: PettingZoo's API and seed tests, state(), infos."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test

import cojump


def test_pettingzoo_parallel_api_without_warnings():
    env = cojump.parallel_env(seed=0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        parallel_api_test(env, num_cycles=300)
    ours = [w for w in caught if "pettingzoo" in str(w.filename) or "cojump" in str(w.filename)]
    assert not ours, [str(w.message) for w in ours]


def test_pettingzoo_seed_test():
    parallel_seed_test(lambda: cojump.parallel_env(seed=3), num_cycles=200)


def test_episode_state_rewards_and_metrics():
    env = cojump.parallel_env(seed=4)
    obs, infos = env.reset(seed=4)
    assert env.agents == ["launcher", "jumper"]
    assert obs["launcher"].shape == (52,) and obs["jumper"].dtype == np.float32
    s = env.state()
    assert s.shape == (107,) and env.state_space.contains(s)
    np.testing.assert_array_equal(s[:52], obs["launcher"])
    np.testing.assert_array_equal(s[52:104], obs["jumper"])
    rng = np.random.default_rng(0)
    for _ in range(2000):
        acts = {a: (30.0 * rng.standard_normal(12)).astype(np.float32) for a in env.agents}
        obs, rew, term, trunc, infos = env.step(acts)
        for a in ("launcher", "jumper"):
            terms = infos[a]["reward_terms"]
            assert list(terms) == list(cojump.REWARD_TERMS)
            assert sum(terms.values()) == pytest.approx(rew[a], abs=1e-9)
        s = env.state()
        np.testing.assert_array_equal(s[:52], obs["launcher"])
        if term["launcher"] or trunc["launcher"]:
            break
    assert env.agents == []
    m = infos["jumper"]["metrics"]
    assert set(m) == set(cojump.METRICS)
    assert m["steps"] >= 1 and m["duration"] == pytest.approx(m["steps"] * 0.02)
    assert m["target_error"] is None or m["target_error"] >= 0.0
    # Random flailing does not succeed: the outcome names how the jump failed.
    assert m["outcome"] in cojump.OUTCOMES and m["outcome"] != "success"
    assert (m["landing_along"] is None) == (m["landing_across"] is None)
    if m["target_error"] is not None:
        assert m["landing_along"] is not None
        assert np.hypot(m["landing_along"], m["landing_across"]) == pytest.approx(m["target_error"])
    assert infos["launcher"]["metrics"] == m
    assert set(infos["launcher"]["episode_reward_terms"]) == set(cojump.REWARD_TERMS)
    with pytest.raises(cojump.EnvError, match="call reset"):
        env.step({a: np.zeros(12) for a in ("launcher", "jumper")})
    env.reset()
    with pytest.raises(cojump.EnvError, match="no action for 'jumper'"):
        env.step({"launcher": np.zeros(12)})
    with pytest.raises(cojump.EnvError, match=r"expected shape \(12,\)"):
        env.step({"launcher": np.zeros(12), "jumper": np.zeros(3)})
