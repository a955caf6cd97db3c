"""The scheduling environments: the Gymnasium API's shapes, seeding to the bit, the physical mode
against `uavsim run`, the fast mode against the scheduler's prediction, masking, and the
vectorised form against the single one.

Runs under ctest with PYTHONPATH=build/python and UAVSIM_BIN (Debian's python3, with numpy)."""
import json
import os
import subprocess
import tempfile
import unittest

import numpy as np

import uavsim
from scheduler_reference import feasibility
from uavsim.env import SchedulingEnv, SchedulingVecEnv

BIN = os.environ["UAVSIM_BIN"]
SHORT = 3  # epochs an episode of the physical tests: 30 minutes of the paper


def action_of(state, matching):
    """The environment's action (tower index per UAV index) for a matching of ids."""
    tower_index = {t["id"]: i for i, t in enumerate(state["towers"])}
    uav_index = {u["id"]: j for j, u in enumerate(state["uavs"])}
    action = np.full(len(state["uavs"]), -1)
    for pair in matching:
        action[uav_index[pair["uav"]]] = tower_index[pair["tower"]]
    return action


def fly(env, seed, choose):
    """One episode; returns the rewards and the observations, every step's."""
    obs, _ = env.reset(seed=seed)
    rewards, observations = [], [obs]
    while True:
        obs, reward, terminated, truncated, _ = env.step(choose(env, obs))
        rewards.append(reward)
        observations.append(obs)
        if terminated or truncated:
            return rewards, observations


def proposed(env, obs):
    state = env.state()
    return action_of(state, uavsim.decide(state, "proposed")["matching"])


def nobody(env, obs):
    return np.full(env.uavs, -1)


class SpacesTest(unittest.TestCase):
    def test_every_array_has_the_shape_and_type_of_its_space(self):
        env = SchedulingEnv(fast=True)
        obs, info = env.reset(seed=4)
        self.assertEqual(info, {"seed": 4, "epoch": 0})
        expected = {"uav_xyz": ((10, 3), np.float32), "uav_next_waypoint": ((10, 3), np.float32),
                    "uav_energy_j": ((10,), np.float32), "uav_soc": ((10,), np.float32),
                    "uav_buffer_frames": ((10,), np.float32), "uav_alive": ((10,), np.int8),
                    "tower_xyz": ((5, 3), np.float32), "tower_frames": ((5,), np.float32),
                    "tower_free_panels": ((5,), np.int32), "mask": ((10, 5), np.int8),
                    "epoch": ((1,), np.int32)}
        self.assertEqual(set(obs), set(expected))
        for key, (shape, dtype) in expected.items():
            self.assertEqual(obs[key].shape, shape, key)
            self.assertEqual(obs[key].dtype, dtype, key)
            self.assertEqual(tuple(env.observation_space[key].shape), shape, key)
        self.assertTrue(env.observation_space.contains(obs))
        self.assertEqual(tuple(env.action_space.shape), (10,))
        self.assertFalse(env.action_space.contains(np.full(10, 5)))  # tower 5 of 0..4
        self.assertTrue(env.action_space.contains(np.full(10, -1)))

    def test_the_mask_is_the_schedulers_feasibility_and_masked_choices_are_dropped(self):
        env = SchedulingEnv(fast=True)
        obs, _ = env.reset(seed=1)
        self.assertTrue(obs["mask"].all())  # every UAV starts full, every tower in reach
        _, _, _, _, info = env.step(np.zeros(10, dtype=int))  # ten UAVs for tower 0's one panel
        self.assertEqual(info["matching"], [{"uav": 0, "tower": 0}])  # served in index order
        self.assertEqual(info["dropped"], list(range(1, 10)))
        # Uncharged, the fleet drains until some pairs leave a UAV under its reserve.
        while obs["mask"].all():
            obs, _, terminated, _, _ = env.step(np.full(10, -1))
            self.assertFalse(terminated, "no pair ever became infeasible")
        np.testing.assert_array_equal(obs["mask"].astype(bool), feasibility(env.state()))
        j, i = map(int, np.argwhere(obs["mask"] == 0)[0])
        action = np.full(10, -1)
        action[j] = i
        _, _, _, _, info = env.step(action)
        self.assertEqual(info["dropped"], [j])
        self.assertEqual(info["matching"], [])


class SeedingTest(unittest.TestCase):
    def test_the_same_seed_gives_the_same_episode_to_the_bit(self):
        for fast in (True, False):
            env = SchedulingEnv(fast=fast, max_epochs=SHORT)
            first, first_obs = fly(env, 3, proposed)
            again, again_obs = fly(SchedulingEnv(fast=fast, max_epochs=SHORT), 3, proposed)
            self.assertEqual(first, again, f"fast={fast}")
            for a, b in zip(first_obs, again_obs):
                for key in a:
                    np.testing.assert_array_equal(a[key], b[key], err_msg=key)
            other, _ = fly(env, 4, proposed)
            self.assertNotEqual(first, other, f"fast={fast}: seed 4 flew seed 3's episode")

    def test_reset_without_a_seed_flies_the_next_one(self):
        env = SchedulingEnv(fast=True)
        self.assertEqual(env.reset()[1]["seed"], 1)  # the scenario's own
        self.assertEqual(env.reset()[1]["seed"], 2)
        self.assertEqual(env.reset(seed=7)[1]["seed"], 7)
        self.assertEqual(env.reset()[1]["seed"], 8)


class PhysicalTest(unittest.TestCase):
    def test_deciding_as_proposed_flies_uavsim_run_and_earns_its_objectives(self):
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([BIN, "run", "--duration", "1800", "--seed", "2", "--no-render", "--no-report",
                            "--quiet", "--out", out], check=True)
            with open(os.path.join(out, "summary.json")) as f:
                program = json.load(f)
        rewards, _ = fly(SchedulingEnv(max_epochs=SHORT), 2, proposed)
        # The reward (normalized, epsilon 0.5) realised each epoch is the run's epoch objective.
        self.assertEqual(rewards, program["epoch_objectives"])

    def test_fast_is_the_schedulers_prediction_and_close_to_physics(self):
        fast, _ = fly(SchedulingEnv(fast=True), 1, proposed)
        env = SchedulingEnv(fast=True)
        env.reset(seed=1)
        state = env.state()
        decision = uavsim.decide(state, "proposed")
        _, reward, _, _, info = env.step(action_of(state, decision["matching"]))
        self.assertAlmostEqual(reward, decision["reward"], places=12)  # Predict's, as the solver's
        self.assertEqual(info["matching"], decision["matching"])
        # The prediction's model of an epoch (straight flights at cruise speed, docs/scheduler.md
        # section 3) against the simulator's: without charging trips the time averages agree
        # within 1 % (0.3 % measured); with them the prediction is the more hopeful (by 9 %,
        # docs/python.md), but both modes rank charging as proposed above none.
        unscheduled = {mode: np.mean(fly(SchedulingEnv(fast=mode), 1, nobody)[0]) for mode in (True, False)}
        self.assertAlmostEqual(unscheduled[True] / unscheduled[False], 1.0, delta=0.01)
        physical, _ = fly(SchedulingEnv(), 1, proposed)
        self.assertGreater(np.mean(physical), unscheduled[False])
        self.assertGreater(np.mean(fast), unscheduled[True])

    def test_a_bad_action_is_refused(self):
        env = SchedulingEnv(fast=True)
        with self.assertRaises(RuntimeError):
            env.step(np.full(10, -1))  # before reset
        env.reset(seed=1)
        with self.assertRaises(ValueError) as shape:
            env.step(np.full(9, -1))
        self.assertIn("(10,)", str(shape.exception))
        with self.assertRaises(ValueError):
            env.step(np.full(10, 0.5))
        with self.assertRaises(ValueError) as bad:
            SchedulingEnv(overrides={"fleet.altitude_m": -5.0})
        self.assertIn("fleet.altitude_m", str(bad.exception))


class VecEnvTest(unittest.TestCase):
    def test_the_vectorised_env_steps_the_single_ones_episodes(self):
        for fast in (True, False):
            vec = SchedulingVecEnv(2, fast=fast, max_epochs=SHORT)
            obs, infos = vec.reset(seed=5)
            self.assertEqual(obs["mask"].shape, (2, 10, 5))
            self.assertEqual([i["seed"] for i in infos], [5, 6])
            singles = [fly(SchedulingEnv(fast=fast, max_epochs=SHORT), s, nobody)[0] for s in (5, 6)]
            rewards = []
            for _ in range(3):
                obs, r, terminated, truncated, infos = vec.step(np.full((2, 10), -1))
                rewards.append(r)
            self.assertTrue(truncated.all())
            self.assertFalse(terminated.any())
            np.testing.assert_array_equal(np.array(rewards).T, np.array(singles))
            # Ended episodes start the next at once, seeds n after the last.
            self.assertEqual([i["seed"] for i in infos], [7, 8])
            self.assertEqual(int(infos[0]["final_observation"]["epoch"][0]), 3)
            self.assertEqual(obs["epoch"].tolist(), [[0], [0]])


if __name__ == "__main__":
    unittest.main()
