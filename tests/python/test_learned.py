"""The learned scheduler (python/uavsim/learned.py, scripts/train-scheduler): a quick training run
writes its files, the same seed gives the same weights to the bit, the policy file's matchings pass
the program's checks, decoding keeps every constraint, and the trained network flies the fast
environment far better than the untrained one.

Runs under ctest with PYTHONPATH=build/python and UAVSIM_BIN (Debian's python3, with numpy and
torch)."""
import glob
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import uavsim
from scheduler_reference import feasibility
from uavsim import learned
from uavsim.env import SchedulingEnv

BIN = os.environ["UAVSIM_BIN"]
SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "scripts", "train-scheduler")
BAD_INPUT = 2


def train(out, *args):
    return subprocess.run([SCRIPT, "--quick", "--out", out, *args], capture_output=True, text=True, timeout=120)


def fly(decide_pairs, seeds):
    """The fast environment's time-average objective over `seeds` (mean over seeds), each epoch's
    pairs (UAV index, tower index) from decide_pairs(state), and the pairs of every epoch."""
    env = SchedulingEnv("paper", fast=True)
    objectives, decisions = [], []
    for seed in seeds:
        env.reset(seed=seed)
        rewards = []
        while True:
            state = env.state()
            pairs = decide_pairs(state)
            decisions.append(pairs)
            action = np.full(env.uavs, -1)
            for j, i in pairs:
                action[j] = i
            _, reward, terminated, truncated, info = env.step(action)
            if info["dropped"]:  # not `assert`, which python -O leaves out
                raise AssertionError(f"decisions dropped: {info['dropped']}")
            rewards.append(reward)
            if terminated or truncated:
                break
        objectives.append(np.mean(rewards))
    return float(np.mean(objectives)), decisions


def index_pairs(state, matching):
    uav = {u["id"]: j for j, u in enumerate(state["uavs"])}
    tower = {t["id"]: i for i, t in enumerate(state["towers"])}
    return [(uav[p["uav"]], tower[p["tower"]]) for p in matching]


def reference_greedy(margin, feasible, panels):
    """decode's rule written as plainly as possible: take the open pair of largest margin while
    it is positive."""
    margin = np.where(feasible, margin, -np.inf)
    free = list(panels)
    chosen = []
    while True:
        j, i = np.unravel_index(np.argmax(margin), margin.shape)
        if not margin[j, i] > 0:
            return sorted(chosen)
        chosen.append((int(j), int(i)))
        margin[j, :] = -np.inf
        free[i] -= 1
        if free[i] == 0:
            margin[:, i] = -np.inf


class TrainedTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = cls.tmp.name
        cls.runs = {name: train(os.path.join(cls.dir, name), *args)
                    for name, args in (("a", ()), ("b", ()), ("seed2", ("--seed", "2")))}

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def out(self, name):
        r = self.runs[name]
        self.assertEqual(r.returncode, 0, r.stderr)
        return os.path.join(self.dir, name)

    def test_a_quick_run_writes_its_files(self):
        out = self.out("a")
        self.assertEqual(sorted(os.listdir(out)), ["learned.py", "training.json", "weights.pt"])
        self.assertIn("train-scheduler:", self.runs["a"].stderr)
        with open(os.path.join(out, "training.json")) as f:
            report = json.load(f)
        self.assertTrue(report["quick"])
        self.assertEqual(report["teacher"], "proposed")
        self.assertGreaterEqual(report["training_seeds"][0], 1000)
        objectives = report["evaluation"]["time_average_objective"]
        for name in ("learned", "imitation_only", "untrained", "proposed", "nearest", "threshold", "comp3"):
            self.assertTrue(math.isfinite(objectives[name]), name)
            self.assertEqual(len(report["evaluation"]["per_seed"][name]), 10)
        for phase in ("after_imitation", "final"):
            for states in ("teacher_states", "learner_states"):
                accuracy = report["imitation_accuracy"][phase][states]
                self.assertGreater(accuracy["uavs"], 0)
                self.assertTrue(0.0 <= accuracy["matching"] <= accuracy["uav_choice"] <= 1.0, accuracy)

    def test_the_same_seed_gives_the_same_weights(self):
        a, b, other = (os.path.join(self.out(n), "weights.pt") for n in ("a", "b", "seed2"))
        with open(a, "rb") as fa, open(b, "rb") as fb, open(other, "rb") as fo:
            bytes_a, bytes_b, bytes_other = fa.read(), fb.read(), fo.read()
        self.assertEqual(bytes_a, bytes_b)
        self.assertNotEqual(bytes_a, bytes_other)  # the comparison can tell weights apart
        model_a, model_b = learned.load_model(a), learned.load_model(b)
        for (name, x), (_, y) in zip(model_a.state_dict().items(), model_b.state_dict().items()):
            self.assertTrue(bool((x == y).all()), name)

    def test_training_beats_the_untrained_network_in_the_fast_environment(self):
        out = self.out("a")
        decide = learned.load_policy(os.path.join(out, "weights.pt"))
        seeds = range(1, 11)
        trained, decisions = fly(lambda s: index_pairs(s, decide(s)), seeds)
        untrained_model = learned.new_model(1)
        untrained, _ = fly(lambda s: index_pairs(s, learned.decide_with(untrained_model, s)), seeds)
        comp3, _ = fly(lambda s: index_pairs(s, uavsim.decide(s, "comp3")["matching"]), seeds)
        threshold, _ = fly(lambda s: index_pairs(s, uavsim.decide(s, "threshold")["matching"]), seeds)
        self.assertTrue(all(decisions), "the trained policy charges some UAV every epoch")
        self.assertGreater(trained, untrained + 0.3)
        self.assertGreater(trained, comp3 + 0.1)
        self.assertGreater(trained, threshold + 0.1)
        with open(os.path.join(out, "training.json")) as f:
            reported = json.load(f)["evaluation"]["time_average_objective"]
        self.assertAlmostEqual(reported["learned"], trained, places=12)
        self.assertAlmostEqual(reported["untrained"], untrained, places=12)
        self.assertAlmostEqual(reported["comp3"], comp3, places=12)

    def test_the_policy_file_passes_the_programs_checks(self):
        policy = "py:" + os.path.join(self.out("a"), "learned.py")
        run = os.path.join(self.dir, "states")
        r = subprocess.run([BIN, "run", "--duration", "1800", "--dump-states", "--no-render", "--no-report",
                            "--quiet", "--out", run], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        files = sorted(glob.glob(os.path.join(run, "states", "epoch_*.json")))
        self.assertGreaterEqual(len(files), 3)
        for path in files:
            r = subprocess.run([BIN, "schedule", "--state", path, "--policy", policy], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(path) as f:
                state = json.load(f)
            matching = json.loads(r.stdout)["matching"]
            self.assertTrue(matching, path)
            self.assertEqual(matching, learned.load_policy(os.path.join(self.out("a"), "weights.pt"))(state))
        flown = os.path.join(self.dir, "flown")
        r = subprocess.run([BIN, "run", "--duration", "1800", "--policy", policy, "--no-render", "--no-report",
                            "--quiet", "--out", flown], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(flown, "summary.json")) as f:
            self.assertEqual(json.load(f)["uavs_alive"], 10)


class DecodeTest(unittest.TestCase):
    def test_decoding_random_scores_keeps_every_constraint(self):
        rng = np.random.default_rng(7)
        taken = 0
        for _ in range(500):
            m, n = int(rng.integers(1, 13)), int(rng.integers(1, 7))
            margin = rng.normal(size=(m, n))
            feasible = rng.random((m, n)) < rng.random()
            panels = rng.integers(1, 4, size=n)
            pairs = learned.decode(margin, feasible, panels)
            taken += len(pairs)
            uavs = [j for j, _ in pairs]
            self.assertEqual(len(uavs), len(set(uavs)), "a UAV at most once")
            for i in range(n):
                self.assertLessEqual(sum(1 for _, t in pairs if t == i), panels[i], "panel limit")
            for j, i in pairs:
                self.assertTrue(feasible[j, i])
                self.assertGreater(margin[j, i], 0)
            free = panels - np.bincount([i for _, i in pairs], minlength=n)
            for j in set(range(m)) - set(uavs):
                for i in range(n):
                    self.assertFalse(feasible[j, i] and margin[j, i] > 0 and free[i] > 0,
                                     "an open pair of positive margin left out")
            self.assertEqual(pairs, reference_greedy(margin, feasible, panels))
        self.assertGreater(taken, 500)

    def test_ties_are_broken_by_index(self):
        margin = np.ones((3, 2))
        self.assertEqual(learned.decode(margin, np.ones((3, 2), bool), [1, 1]), [(0, 0), (1, 1)])
        self.assertEqual(learned.decode(-margin, np.ones((3, 2), bool), [1, 1]), [])


class FeaturesTest(unittest.TestCase):
    def test_feasibility_is_the_schedulers_and_matchings_are_feasible(self):
        rng = np.random.default_rng(3)
        model = learned.new_model(5)
        env = SchedulingEnv("paper", fast=True)
        pairs_seen = 0
        for seed in (1000, 1001, 1002):
            obs, _ = env.reset(seed=seed)
            while True:
                state = env.state()
                feats = learned.features(state)
                np.testing.assert_array_equal(feats["feasible"], obs["mask"].astype(bool))
                np.testing.assert_array_equal(feats["feasible"], feasibility(state))
                self.assertTrue(np.isfinite(feats["pair"]).all() and np.isfinite(feats["stay"]).all())
                margin = rng.normal(size=feats["feasible"].shape)
                for pairs in (learned.decode(margin, feats["feasible"], feats["panels"]),
                              index_pairs(state, learned.decide_with(model, state))):
                    pairs_seen += len(pairs)
                    for j, i in pairs:
                        self.assertTrue(feats["feasible"][j, i])
                obs, _, terminated, truncated, info = env.step(learned.action(feats, pairs))
                self.assertEqual(info["dropped"], [])
                if terminated or truncated:
                    break
        self.assertGreater(pairs_seen, 0)

    def test_a_pairs_reward_gain_is_the_environments(self):
        env = SchedulingEnv("paper", fast=True)
        rewards = {}
        for tag, pairs in (("stay", []), ("one", [(3, 1)])):
            env.reset(seed=1000)
            for _ in range(2):
                state = env.state()
                env.step(learned.action(learned.features(state), index_pairs(state, uavsim.decide(state)["matching"])))
            state = env.state()
            feats = learned.features(state)
            _, rewards[tag], *_ = env.step(learned.action(feats, pairs))
        gain = feats["pair"][3, 1, learned.PAIR_FEATURES.index("delta_reward")] / len(state["uavs"])
        self.assertTrue(feats["feasible"][3, 1])
        self.assertAlmostEqual(rewards["one"] - rewards["stay"], float(gain), places=6)


class CommandLineTest(unittest.TestCase):
    def test_help_and_bad_arguments(self):
        r = subprocess.run([SCRIPT, "--help"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0)
        for option in ("--out", "--minutes", "--seed", "--quick"):
            self.assertIn(option, r.stdout)
        for args, words in ((["--minutes", "0"], "--minutes 0"), (["--minutes", "nan"], "--minutes nan"),
                            (["--seed", "-1"], "--seed -1"), (["--quick", "--minutes", "3"], "exclude"),
                            (["--bogus"], "unrecognized")):
            r = subprocess.run([SCRIPT, *args], capture_output=True, text=True)
            self.assertEqual(r.returncode, BAD_INPUT, args)
            self.assertIn(words, r.stderr)
            self.assertNotIn("Traceback", r.stderr)

    def test_the_package_does_not_import_torch(self):
        r = subprocess.run([sys.executable, "-c", "import sys, uavsim, uavsim.env; print('torch' in sys.modules)"],
                           capture_output=True, text=True)
        self.assertEqual(r.stdout.strip(), "False", r.stderr)


if __name__ == "__main__":
    unittest.main()
