"""Python policies on the command line (`--policy py:FILE.py`) in run, schedule and compare: a
file deciding as proposed flies what proposed flies, to the byte; its matchings are checked like
any policy's, a bad one exit status 2 naming the epoch and the pair, with no run folder written.

Runs under ctest with PYTHONPATH=build/python and UAVSIM_BIN (Debian's python3, with numpy)."""
import json
import os
import subprocess
import tempfile
import unittest

BIN = os.environ["UAVSIM_BIN"]
BAD_INPUT = 2

PROPOSED = '''import uavsim


def decide(state):
    return uavsim.decide(state, "proposed")["matching"]
'''


def uavsim_cli(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True)


class PythonFileTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def policy(self, name, text):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(text)
        return "py:" + path

    def run_folder(self, policy, name):
        out = os.path.join(self.dir, name)
        r = uavsim_cli("run", "--duration", "1800", "--policy", policy, "--dump-states", "--no-render",
                       "--no-report", "--quiet", "--out", out)
        return r, out

    def test_a_file_deciding_as_proposed_flies_what_proposed_flies(self):
        r, python = self.run_folder(self.policy("as_proposed.py", PROPOSED), "python")
        self.assertEqual(r.returncode, 0, r.stderr)
        r, program = self.run_folder("proposed", "program")
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("telemetry.csv", "towers.csv", "events.csv", "contents.csv", "states/epoch_3.json"):
            with open(os.path.join(python, name), "rb") as a, open(os.path.join(program, name), "rb") as b:
                self.assertEqual(a.read(), b.read(), name)
        summaries = []
        for folder in (python, program):
            with open(os.path.join(folder, "summary.json")) as f:
                summaries.append({k: v for k, v in json.load(f).items()
                                  if k not in ("policy", "wall_time_s", "realtime_factor")})
        self.assertEqual(summaries[0], summaries[1])
        with open(os.path.join(python, "summary.json")) as f:
            self.assertTrue(json.load(f)["policy"].startswith("py:"))

        state = os.path.join(program, "states", "epoch_2.json")
        schedule = [json.loads(uavsim_cli("schedule", "--state", state, "--policy", p).stdout)
                    for p in (self.policy("again.py", PROPOSED), "proposed")]
        for key in ("matching", "reward", "r_data", "r_power"):
            self.assertEqual(schedule[0][key], schedule[1][key], key)
        self.assertEqual(schedule[0]["solver"], "external")

    def test_a_bad_matching_is_bad_input_naming_the_epoch_and_the_pair(self):
        cases = {
            "unknown.py": ('[{"uav": 0, "tower": 99}]', "tower 99"),
            "twice.py": ('[{"uav": 3, "tower": 0}, {"uav": 3, "tower": 1}]', "uav 3"),
            "crowded.py": ('[{"uav": 1, "tower": 2}, {"uav": 2, "tower": 2}]', "tower 2"),
            "shape.py": ('{"uav": 1}', "expected a list"),
        }
        for name, (matching, pair) in cases.items():
            epoch = 2 if name == "crowded.py" else 1
            text = (f"calls = 0\n\ndef decide(state):\n    global calls\n    calls += 1\n"
                    f"    return {matching} if calls == {epoch} else []\n")
            r, out = self.run_folder(self.policy(name, text), "run-" + name)
            self.assertEqual(r.returncode, BAD_INPUT, name + ": " + r.stderr)
            self.assertIn(f"epoch {epoch}", r.stderr, name)
            self.assertIn(pair, r.stderr, name)
            self.assertFalse(os.path.exists(os.path.join(out, "summary.json")), name)

    def test_files_that_cannot_be_policies_are_bad_input(self):
        cases = {
            "py:" + os.path.join(self.dir, "missing.py"): "no such file",
            "py:" + os.path.join(self.dir, "policy.txt"): "not a .py file",
            self.policy("nodecide.py", "x = 1\n"): "defines no callable decide(state)",
            self.policy("broken.py", "import no_such_module\n"): "ModuleNotFoundError",
        }
        for policy, message in cases.items():
            r, _ = self.run_folder(policy, "r")
            self.assertEqual(r.returncode, BAD_INPUT, policy + ": " + r.stderr)
            self.assertIn(message, r.stderr, policy)

    def test_an_error_in_decide_stops_the_run_naming_the_epoch(self):
        r, out = self.run_folder(self.policy("raises.py", "def decide(state):\n    raise KeyError('tower')\n"), "r")
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("epoch 1", r.stderr)
        self.assertIn("KeyError", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "summary.json")))

    def test_compare_flies_a_python_policy_beside_the_others(self):
        out = os.path.join(self.dir, "compare")
        policy = self.policy("as_proposed.py", PROPOSED)
        r = uavsim_cli("compare", "--policies", "proposed," + policy, "--seeds", "2", "--duration", "1200",
                       "--no-train", "--quiet", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "compare.json")) as f:
            manifest = json.load(f)
        self.assertEqual(manifest["policies"], ["proposed", "py-as_proposed"])
        objectives = {}
        for run in manifest["runs"]:
            with open(os.path.join(out, run["dir"], "summary.json")) as f:
                objectives[(run["policy"], run["seed"])] = json.load(f)["epoch_objectives"]
        for seed in (1, 2):
            self.assertEqual(objectives[("proposed", seed)], objectives[("py-as_proposed", seed)])
        self.assertTrue(os.path.exists(os.path.join(out, "report.html")))
        os.makedirs(os.path.join(self.dir, "other"))
        same_stem = self.policy(os.path.join("other", "as_proposed.py"), PROPOSED)
        clash = uavsim_cli("compare", "--policies", policy + "," + same_stem, "--no-train", "--out", out)
        self.assertEqual(clash.returncode, BAD_INPUT, clash.stderr)
        self.assertIn("py-as_proposed", clash.stderr)

if __name__ == "__main__":
    unittest.main()
