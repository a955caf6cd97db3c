"""The Python module against the program: the same scenario loading and messages, the fleet and
towers as arrays of the documented shapes and types, the scheduler's state and decisions as the
documented dicts, and a run stepped from Python that ends where `uavsim run` ends, to the byte.

Runs under ctest with PYTHONPATH=build/python and UAVSIM_BIN (Debian's python3, with numpy)."""
import json
import os
import subprocess
import tempfile
import unittest

import numpy as np
from PIL import Image

import uavsim

BIN = os.environ["UAVSIM_BIN"]


def wall_clock_free(summary):
    """summary.json less the fields that differ between two runs of one scenario."""
    return {k: v for k, v in summary.items() if k not in ("wall_time_s", "realtime_factor")}


class SimulationTest(unittest.TestCase):
    def test_arrays_have_the_documented_shapes_and_types(self):
        sim = uavsim.Simulation()
        uavs = sim.uavs()
        self.assertEqual(uavs["xyz"].shape, (10, 3))
        self.assertEqual(uavs["velocity"].shape, (10, 3))
        for key in ("energy_j", "soc", "power_w"):
            self.assertEqual(uavs[key].shape, (10,), key)
            self.assertEqual(uavs[key].dtype, np.float64, key)
        self.assertEqual(uavs["alive"].dtype, np.bool_)
        self.assertEqual(uavs["buffer_frames"].dtype, np.int32)
        self.assertEqual(list(uavs["id"]), list(range(10)))
        self.assertEqual(set(uavs["mode"]), {"survey"})
        towers = sim.towers()
        self.assertEqual(towers["xyz"].shape, (5, 3))
        self.assertEqual(list(towers["panels"]), [1] * 5)
        self.assertEqual(list(towers["free_panels"]), [1] * 5)
        # The paper's first waypoints, at the first altitude layer and above.
        self.assertAlmostEqual(uavs["xyz"][0][0], 125.0)
        self.assertAlmostEqual(uavs["xyz"][0][1], 1075.0)

    def test_stepping_moves_the_clock_and_drains_the_batteries(self):
        sim = uavsim.Simulation()
        full = sim.uavs()["energy_j"].copy()
        sim.step(240)
        self.assertAlmostEqual(sim.time_s, 1.0)
        sim.run_until(30.0)
        self.assertAlmostEqual(sim.time_s, 30.0)
        self.assertTrue(np.all(sim.uavs()["energy_j"] < full))
        self.assertEqual(sim.epoch, 0)
        sim.run_epoch()
        self.assertAlmostEqual(sim.time_s, 600.0)
        self.assertFalse(sim.done)
        with self.assertRaises(ValueError):
            sim.step(-1)

    def test_bad_input_raises_the_messages_the_program_prints(self):
        with self.assertRaises(ValueError) as bad_key:
            uavsim.Simulation(overrides={"fleet.altitud_m": 120.0})
        self.assertIn("unknown key 'fleet.altitud_m'", str(bad_key.exception))
        with self.assertRaises(ValueError) as out_of_range:
            uavsim.Simulation(overrides={"fleet.altitude_m": -5.0})
        program = subprocess.run([BIN, "scenario", "--set", "fleet.altitude_m=-5.0"], capture_output=True,
                                 text=True)
        self.assertEqual(program.returncode, 2)
        # The same words; only where the value came from is named differently.
        self.assertIn("key 'fleet.altitude_m' = -5 is out of range; allowed: (0, 10000]", str(out_of_range.exception))
        self.assertIn("key 'fleet.altitude_m' = -5 is out of range; allowed: (0, 10000]", program.stderr)
        with self.assertRaises(ValueError) as policy:
            uavsim.Simulation(policy="greedy")
        self.assertIn("allowed: none, proposed", str(policy.exception))
        with self.assertRaises(ValueError):
            uavsim.Simulation(overrides={"fleet.altitude_m": object()})

    def test_overrides_take_python_values(self):
        sim = uavsim.Simulation("city", overrides={"fleet.uavs": 20, "towers.count": 4, "map.size_m": 2000.0,
                                                   "map.regions_per_side": 16, "charging.departure": "in_time"},
                                seed=3)
        self.assertEqual(sim.uavs()["xyz"].shape, (20, 3))
        self.assertEqual(sim.towers()["xyz"].shape, (4, 3))
        self.assertEqual(sim.summary()["seed"], 3)
        # A list of tables from a list of dicts: only UAV 0 carries a camera, so only it captures.
        cameras = uavsim.Simulation(overrides={"sensors": [{"name": "low", "uavs": [0], "pitch_deg": -45.0}]})
        cameras.run_until(120.0)
        self.assertTrue(np.all(cameras.uavs()["buffer_frames"][1:] == 0))
        self.assertGreater(cameras.uavs()["buffer_frames"][0], 0)


class RunTest(unittest.TestCase):
    def test_a_run_stepped_from_python_ends_as_the_programs(self):
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([BIN, "run", "--duration", "1200", "--no-render", "--no-report", "--quiet",
                            "--out", out], check=True)
            with open(os.path.join(out, "summary.json")) as f:
                program = json.load(f)
        sim = uavsim.Simulation()
        sim.run_until(1200.0)
        self.assertEqual(wall_clock_free(sim.summary()), wall_clock_free(program))

    def test_the_state_is_the_schedulers_and_decide_is_uavsim_schedule(self):
        sim = uavsim.Simulation()
        sim.run_until(10.0)
        state = sim.state()
        self.assertEqual(len(state["uavs"]), 10)
        self.assertEqual(len(state["towers"]), 5)
        decision = uavsim.decide(state, "proposed")
        with tempfile.TemporaryDirectory() as out:
            path = os.path.join(out, "state.json")
            with open(path, "w") as f:
                json.dump(state, f)
            program = json.loads(subprocess.run([BIN, "schedule", "--state", path, "--policy", "proposed"],
                                                capture_output=True, text=True, check=True).stdout)
        for key in ("matching", "reward", "r_data", "r_power", "solver"):
            self.assertEqual(decision[key], program[key], key)
        with self.assertRaises(ValueError) as bad:
            uavsim.decide({"uavs": []}, "proposed")
        self.assertIn("state", str(bad.exception))
        with self.assertRaises(ValueError):
            uavsim.decide(state, "greedy")


class WriteTest(unittest.TestCase):
    def test_write_writes_the_run_folder_uavsim_run_writes(self):
        with tempfile.TemporaryDirectory() as out:
            program, python = os.path.join(out, "program"), os.path.join(out, "python")
            subprocess.run([BIN, "run", "--duration", "1800", "--dump-states", "--no-render", "--no-report",
                            "--quiet", "--out", program], check=True)
            sim = uavsim.Simulation()
            sim.run_until(900.0)
            sim.write(python)  # halfway: the log goes on
            sim.run_until(1800.0)
            sim.write(python, dump_states=True)
            names = sorted(os.path.relpath(os.path.join(d, f), program)
                           for d, _, files in os.walk(program) for f in files)
            self.assertEqual(names, sorted(os.path.relpath(os.path.join(d, f), python)
                                           for d, _, files in os.walk(python) for f in files))
            for name in names:
                with open(os.path.join(program, name)) as a, open(os.path.join(python, name)) as b:
                    expected, got = a.read(), b.read()
                if name == "summary.json":
                    self.assertEqual(wall_clock_free(json.loads(got)), wall_clock_free(json.loads(expected)))
                elif name == "decisions.csv":  # its last column is the wall time of each decision
                    self.assertEqual([line.rsplit(",", 1)[0] for line in got.splitlines()],
                                     [line.rsplit(",", 1)[0] for line in expected.splitlines()])
                else:
                    self.assertEqual(got, expected, name)
            with self.assertRaises(RuntimeError):
                sim.write(os.path.join(program, "summary.json", "inside-a-file"))


class RenderTest(unittest.TestCase):
    def test_a_frame_rendered_now_is_the_datasets_frame_of_that_capture(self):
        flown = uavsim.Simulation()
        ticks = 0
        while not flown.uavs()["buffer_frames"].any():  # the first capture, on a UAV's arrival
            flown.step()
            ticks += 1
        uav = int(np.argmax(flown.uavs()["buffer_frames"]))
        # The capture took the pose the UAV had as that step began: a twin stops one step short.
        twin = uavsim.Simulation()
        twin.step(ticks - 1)
        frame = twin.render(uav)
        self.assertEqual((frame.shape, frame.dtype), ((224, 224, 3), np.uint8))
        images = twin.render(uav, width=64, height=48, outputs=("rgb", "depth", "segmentation"))
        self.assertEqual(images["rgb"].shape, (48, 64, 3))
        self.assertEqual((images["depth"].shape, images["depth"].dtype), ((48, 64), np.float32))
        self.assertEqual((images["segmentation"].shape, images["segmentation"].dtype), ((48, 64), np.uint8))
        with tempfile.TemporaryDirectory() as out:
            flown.write(out)
            subprocess.run([BIN, "render", out, "--test-frames", "0", "--quiet"], check=True)
            with open(os.path.join(out, "dataset", "manifest.jsonl")) as f:
                entries = [json.loads(line) for line in f]
            first = min((e for e in entries if e["uav"] == uav and e["file"].endswith("_f0.png")),
                        key=lambda e: e["t_s"])
            self.assertAlmostEqual(first["t_s"], twin.time_s, places=9)
            dataset = np.asarray(Image.open(os.path.join(out, "dataset", first["file"])).convert("RGB"))
        np.testing.assert_array_equal(frame, dataset)

    def test_bad_render_requests_name_what_is_allowed(self):
        sim = uavsim.Simulation()
        for kwargs, message in (({"uav": 10}, "0 to 9"), ({"uav": 0, "outputs": ("thermal",)}, "rgb, depth"),
                                ({"uav": 0, "width": 4}, "8 to 4096"), ({"uav": 0, "camera": "rear"}, "nadir")):
            with self.assertRaises(ValueError) as bad:
                sim.render(**kwargs)
            self.assertIn(message, str(bad.exception), kwargs)
        blind = uavsim.Simulation(overrides={"sensors": [{"name": "nadir", "uavs": [1]}]})
        with self.assertRaises(ValueError) as none:
            blind.render(0)
        self.assertIn("carries no camera", str(none.exception))


class PythonPolicyTest(unittest.TestCase):
    def test_a_python_policy_deciding_as_proposed_flies_the_run_proposed_flies(self):
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([BIN, "run", "--duration", "1800", "--policy", "proposed", "--no-render",
                            "--no-report", "--quiet", "--out", out], check=True)
            with open(os.path.join(out, "summary.json")) as f:
                program = json.load(f)
        asked = []

        def decide(state):
            asked.append(len(state["uavs"]))
            return uavsim.decide(state, "proposed")["matching"]

        sim = uavsim.Simulation(policy=decide)
        sim.run_until(1800.0)
        summary = sim.summary()
        self.assertEqual(asked, [10, 10, 10])  # one decision an epoch
        self.assertEqual(summary.pop("policy"), "python")
        program.pop("policy")
        self.assertEqual(wall_clock_free(summary), wall_clock_free(program))

    def test_a_bad_matching_is_refused_naming_the_epoch_and_the_pair(self):
        sim = uavsim.Simulation(policy=lambda state: [{"uav": 0, "tower": 99}])
        with self.assertRaises(ValueError) as bad:
            sim.run_epoch()
        self.assertIn("epoch 1", str(bad.exception))
        self.assertIn("99", str(bad.exception))
        twice = uavsim.Simulation(policy=lambda state: [{"uav": 0, "tower": 0}, {"uav": 0, "tower": 1}])
        with self.assertRaises(ValueError) as again:
            twice.run_epoch()
        self.assertIn("epoch 1", str(again.exception))
        with self.assertRaises(ValueError) as shape:
            uavsim.Simulation(policy=lambda state: 42).run_epoch()
        self.assertIn("expected a list", str(shape.exception))

    def test_an_error_in_the_policy_reaches_its_caller(self):
        def broken(state):
            raise KeyError("no such tower")

        with self.assertRaises(KeyError):
            uavsim.Simulation(policy=broken).run_epoch()
        with self.assertRaises(ValueError):
            uavsim.Simulation(policy=3)


if __name__ == "__main__":
    unittest.main()
