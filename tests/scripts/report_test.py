#!/usr/bin/python3
"""Tests of scripts/report on tiny synthetic run folders built in a temporary directory.

Run with Debian's python3, which has python3-matplotlib:
    /usr/bin/python3 tests/scripts/report_test.py
UAVSIM_REPORT names the script (ctest sets it); by default the one in this checkout.
"""
import base64
import csv
import importlib.machinery
import importlib.util
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ElementTree
from html.parser import HTMLParser

HERE = os.path.dirname(os.path.abspath(__file__))
REPORT = os.environ.get("UAVSIM_REPORT") or os.path.join(HERE, "..", "..", "scripts", "report")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

CAPACITY_J = 367696.8  # the paper's battery, 5,870 mAh at 17.4 V
T_975_2 = 4.3027  # Student's t, 97.5th percentile, 2 degrees of freedom, from a printed table
SINGLE_PLOTS = ("energy", "data_per_tower", "data_boxes")
COMPARE_PLOTS = ("energy", "data_total", "data_per_tower", "data_box_final", "data_box_over_time")
TRAINING_PLOTS = ("training_curves", "training_mean")


def load_report_module():
    loader = importlib.machinery.SourceFileLoader("uavsim_report", REPORT)
    spec = importlib.util.spec_from_loader("uavsim_report", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def jain(frames):
    total = sum(frames)
    return total * total / (len(frames) * sum(f * f for f in frames)) if total else 0.0


def edit_lines(path, change):
    """Rewrites the text file at `path` as change(its lines); returns the path."""
    with open(path) as f:
        lines = f.read().splitlines()
    with open(path, "w") as f:
        f.write("\n".join(change(lines)) + "\n")
    return path


def edit_json(path, change):
    """Rewrites the JSON file at `path` after `change` has modified its parsed content in place."""
    with open(path) as f:
        content = json.load(f)
    change(content)
    with open(path, "w") as f:
        json.dump(content, f)


class TableParser(HTMLParser):
    """Every <table> of a page as its rows, each a list of its cells' text (tags inside dropped)."""

    def __init__(self):
        super().__init__()
        self.tables, self.cell = [], None

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.tables.append([])
        elif tag == "tr":
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self.cell = []

    def handle_endtag(self, tag):
        if tag in ("td", "th"):
            self.tables[-1][-1].append("".join(self.cell).strip())
            self.cell = None

    def handle_data(self, data):
        if self.cell is not None:
            self.cell.append(data)


def table_rows(text, header):
    """The rows under `header` (the first row's cells) of the one table of the page that has it,
    keyed by their first cell."""
    parser = TableParser()
    parser.feed(text)
    found = [t for t in parser.tables if t and t[0] == list(header)]
    if len(found) != 1:
        raise AssertionError(f"{len(found)} tables with the header {header}")
    return {row[0]: row[1:] for row in found[0][1:]}


def visible_text(text):
    """The page without its embedded PNGs: base64 holds every short number somewhere."""
    return re.sub(r"data:image/png;base64,[A-Za-z0-9+/=]*", "data:", text)


def make_run(folder, policy, seed, mean_soc, frames, accuracies=None, reward=0.5, uavs=2,
             duration_s=1800):
    """A run folder as `uavsim run` writes it, shrunk: `uavs` UAVs whose energy falls linearly to
    mean_soc of a full battery, towers whose frames grow linearly to `frames`, and where
    accuracies is given a training.json with those test accuracies (None: a tower not trained)."""
    os.makedirs(folder)
    times = list(range(0, duration_s + 1, 300))
    with open(os.path.join(folder, "telemetry.csv"), "w") as f:
        f.write("t_s,uav,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,speed_mps,thrust_n,power_w,energy_j,"
                "soc,mode\n")
        for t in times:
            for u in range(uavs):
                soc = 1.0 - (1.0 - mean_soc) * t / duration_s
                f.write(f"{t:.3f},{u},100,200,100,0,0,0,0,13.484,128.9,{soc * CAPACITY_J:.3f},"
                        f"{soc:.6f},survey\n")
    with open(os.path.join(folder, "towers.csv"), "w") as f:
        f.write("t_s,tower,frames,contents\n")
        for t in times:
            for i, final in enumerate(frames):
                f.write(f"{t:.3f},{i},{final * t // duration_s},{final * t // duration_s // 4}\n")
    summary = {
        "scenario": "tiny", "seed": seed, "policy": policy, "epsilon": None,
        "sim_time_s": float(duration_s), "wall_time_s": 1.0, "uavs_alive": uavs,
        "time_average_reward": reward, "time_average_objective": reward * 0.9,
        "jain_index": jain(frames), "mean_soc": mean_soc, "tower_frames": list(frames),
        "uavs": [{"id": u, "soc": mean_soc} for u in range(uavs)],
    }
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    if accuracies is not None:
        towers = []
        for i, acc in enumerate(accuracies):
            if acc is None:
                towers.append({"tower": i, "frames": 0, "class_frames": {}, "trained": False,
                               "train_loss": [], "train_accuracy": [], "test_accuracy": None,
                               "test_loss": None})
                continue
            towers.append({
                "tower": i, "frames": frames[i],
                "class_frames": {"default": frames[i] - 2, "smoke": 1, "fire": 1},
                "trained": True,
                "train_loss": [1.0, 0.6, 0.4, 0.3], "train_accuracy": [0.5, 0.7, 0.8, acc],
                "test_accuracy": acc, "test_loss": 1.0 - acc})
        trained = [a for a in accuracies if a is not None]
        training = {
            "model": "cnn", "input_size": 64, "epochs": 4, "batch": 77, "lr": 0.001,
            "threads": 2, "seed": 1, "test_frames": 30, "wall_s": 1.5, "towers": towers,
            "total_accuracy": statistics.fmean(trained),
            "accuracy_std": 100 * statistics.pstdev(trained),
            "total_loss": statistics.fmean(1.0 - a for a in trained)}
        with open(os.path.join(folder, "training.json"), "w") as f:
            json.dump(training, f, indent=2)
    return summary


def make_comparison(out_dir, cases):
    """cases: {policy: [(seed, kwargs of make_run), ...]} in the comparison's policy order."""
    runs, summaries = [], {}
    for policy, seeds in cases.items():
        for seed, kwargs in seeds:
            rel = os.path.join(policy, f"seed{seed}")
            summaries[(policy, seed)] = make_run(os.path.join(out_dir, rel), policy, seed,
                                                 **{"duration_s": 6000, **kwargs})
            runs.append({"policy": policy, "seed": seed, "dir": rel})
    seeds = sorted({seed for entries in cases.values() for seed, _ in entries})
    with open(os.path.join(out_dir, "compare.json"), "w") as f:
        json.dump({"scenario": "tiny", "policies": list(cases), "seeds": seeds, "runs": runs}, f)
    return summaries


def spread_around(level, offsets, towers=5):
    """Tower accuracies around `level`: the towers' offsets from it."""
    return [round(level + o, 4) for o in offsets[:towers]]


# Each of the paper's findings holds, by margins that three seeds settle: comp1 keeps the most
# energy; proposed is close to comp1 on energy and to comp2 on data; comp3 is the worst on energy
# and the least even; proposed has the lowest spread of tower accuracy; proposed and comp2 train
# more accurate towers than comp1 and comp3. Runs of 100 minutes.
TIGHT, WIDE = (0.001, -0.001, 0.0005, -0.0005, 0.0), (0.02, -0.02, 0.01, -0.01, 0.0)
TRUE_CASE = {
    "proposed": [(1, dict(mean_soc=0.78, frames=[190, 185, 195, 190, 188],
                          accuracies=spread_around(0.95, TIGHT))),
                 (2, dict(mean_soc=0.76, frames=[180, 192, 186, 190, 184],
                          accuracies=spread_around(0.951, TIGHT))),
                 (3, dict(mean_soc=0.77, frames=[186, 188, 190, 184, 192],
                          accuracies=spread_around(0.949, TIGHT)))],
    "comp1": [(1, dict(mean_soc=0.82, frames=[150, 120, 160, 130, 140],
                       accuracies=spread_around(0.92, WIDE))),
              (2, dict(mean_soc=0.81, frames=[140, 150, 120, 150, 130],
                       accuracies=spread_around(0.921, WIDE))),
              (3, dict(mean_soc=0.83, frames=[130, 140, 150, 120, 150],
                       accuracies=spread_around(0.919, WIDE)))],
    "comp2": [(1, dict(mean_soc=0.60, frames=[200, 205, 195, 200, 198],
                       accuracies=spread_around(0.96, WIDE))),
              (2, dict(mean_soc=0.62, frames=[202, 198, 200, 204, 196],
                       accuracies=spread_around(0.961, WIDE))),
              (3, dict(mean_soc=0.61, frames=[199, 201, 203, 197, 200],
                       accuracies=spread_around(0.959, WIDE)))],
    "comp3": [(1, dict(mean_soc=0.50, frames=[300, 200, 60, 30, 10],
                       accuracies=[0.96, 0.95, 0.90, 0.85, None])),
              (2, dict(mean_soc=0.52, frames=[250, 20, 220, 40, 70],
                       accuracies=[0.96, 0.86, 0.95, 0.87, 0.90])),
              (3, dict(mean_soc=0.51, frames=[20, 260, 40, 230, 60],
                       accuracies=[0.85, 0.97, 0.86, 0.95, 0.90]))],
}

# Each finding fails as clearly: comp2 keeps the most energy; proposed is far from comp1 on
# energy and from comp2 on data; comp1 is the worst on energy and the least even, comp3 not; proposed has
# the widest spread of accuracy; comp1 trains the most accurate towers.
FALSE_CASE = {
    "proposed": [(k, dict(mean_soc=0.50 + d, frames=[100, 20, 90, 10, 80],
                          accuracies=spread_around(0.90 + d, WIDE))) for k, d in
                 ((1, 0.0), (2, 0.01), (3, -0.01))],
    "comp1": [(k, dict(mean_soc=0.40 + d, frames=[300, 10, 10, 10, 10],
                       accuracies=spread_around(0.97 + d, TIGHT))) for k, d in
              ((1, 0.0), (2, -0.01), (3, 0.01))],
    "comp2": [(k, dict(mean_soc=0.90 + d, frames=[200, 200, 200, 200, 200],
                       accuracies=spread_around(0.91 + d, TIGHT))) for k, d in
              ((1, 0.0), (2, 0.005), (3, -0.005))],
    "comp3": [(k, dict(mean_soc=0.70 + d, frames=[150, 150, 150, 150, 150],
                       accuracies=spread_around(0.95 + d, TIGHT))) for k, d in
              ((1, 0.0), (2, 0.004), (3, -0.004))],
}


class ReportTestCase(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="report_test-")
        self.addCleanup(shutil.rmtree, self.tmp, ignore_errors=True)

    def path(self, *parts):
        return os.path.join(self.tmp, *parts)

    def report(self, *args):
        return subprocess.run([PYTHON, REPORT, *args], capture_output=True, text=True,
                              timeout=300)

    def assert_ok(self, result):
        self.assertEqual(result.returncode, 0, msg=result.stderr)

    def snapshot(self, folder):
        """Every file under folder with its bytes."""
        files = {}
        for root, _, names in os.walk(folder):
            for name in names:
                full = os.path.join(root, name)
                with open(full, "rb") as f:
                    files[os.path.relpath(full, folder)] = f.read()
        return files

    def assert_plots(self, folder, names):
        for name in names:
            png = os.path.join(folder, name + ".png")
            svg = os.path.join(folder, name + ".svg")
            self.assertTrue(os.path.isfile(png), png)
            self.assertTrue(os.path.isfile(svg), svg)
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", png)
            self.assertTrue(ElementTree.parse(svg).getroot().tag.endswith("svg"), svg)

    def assert_self_contained(self, html_path, plots_dir, plots_link):
        with open(html_path, encoding="utf-8") as f:
            text = f.read()
        self.assertNotIn("http://", text)
        self.assertNotIn("https://", text)
        self.assertNotIn("<script", text)
        self.assertNotRegex(text, r"<link\b")
        self.assertNotRegex(text, r"url\(")
        sources = re.findall(r'src="([^"]*)"', text)
        self.assertTrue(sources)
        for src in sources:
            self.assertTrue(src.startswith("data:image/png;base64,"), src[:60])
        # Every PNG next to the report is the one embedded in it, and every link points at a
        # file that is there.
        embedded = {base64.b64decode(src.split(",", 1)[1]) for src in sources}
        for name in sorted(os.listdir(plots_dir)):
            if name.endswith(".png"):
                with open(os.path.join(plots_dir, name), "rb") as f:
                    self.assertIn(f.read(), embedded, name)
        links = re.findall(r'href="([^"#][^"]*)"', text)
        self.assertTrue(any(link.endswith(".svg") for link in links))
        for link in links:
            self.assertTrue(link.startswith(plots_link + "/"), link)
            self.assertTrue(os.path.isfile(os.path.join(os.path.dirname(html_path), link)), link)
        return text


class SingleRunTest(ReportTestCase):
    def test_files_plots_and_numbers(self):
        run = self.path("run")
        make_run(run, "proposed", 3, 0.7342, [12, 30, 25, 0, 18],
                 accuracies=[0.91, 0.955, 0.94, None, 0.935], reward=0.6789)
        result = self.report(run)
        self.assert_ok(result)
        self.assertEqual(result.stdout.strip(), os.path.join(run, "report.html"))
        self.assert_plots(os.path.join(run, "report"), SINGLE_PLOTS + ("training",))
        text = self.assert_self_contained(os.path.join(run, "report.html"),
                                          os.path.join(run, "report"), "report")
        # The summary's figures, each in its row. Jain: 85^2 / (5 (144 + 900 + 625 + 0 + 324)) =
        # 7225 / 9965 = 0.72504; the objective is make_run's 0.9 x the reward, 0.61101.
        self.assertEqual(table_rows(text, ("figure", "value")), {
            "time-average reward (the policy's own)": ["0.679"],
            "time-average objective (comparable across policies)": ["0.611"],
            "final mean state of charge": ["73.4 %"],
            "Jain index of the towers' frames": ["0.725"],
            "UAVs alive": ["2 of 2"],
            "frames held by all towers": ["85"],
            "frames at Tower #1": ["12"], "frames at Tower #2": ["30"],
            "frames at Tower #3": ["25"], "frames at Tower #4": ["0"],
            "frames at Tower #5": ["18"]})
        # The training table: per tower frames, classes (make_run: 1 fire, 1 smoke, the rest
        # default), test accuracy and loss (1 - accuracy), the untrained tower, the paper's totals:
        # the mean 3.74 / 4 = 93.5 %, the population deviation sqrt((25^2 + 20^2 + 5^2 + 0) / 4)
        # = 16.20 thousandths = 1.620 points (the sample deviation would be 1.871), the mean loss.
        self.assertEqual(table_rows(text, ("", "frames", "classes", "test accuracy", "test loss")), {
            "Tower #1": ["12", "default 10, fire 1, smoke 1", "91.0 %", "0.090"],
            "Tower #2": ["30", "default 28, fire 1, smoke 1", "95.5 %", "0.045"],
            "Tower #3": ["25", "default 23, fire 1, smoke 1", "94.0 %", "0.060"],
            "Tower #4": ["0", "", "not trained (no frames)", "—"],
            "Tower #5": ["18", "default 16, fire 1, smoke 1", "93.5 %", "0.065"],
            "Total Accuracy": ["", "", "93.5 %", ""],
            "Standard Deviation": ["", "", "1.620", ""],
            "Total Loss": ["", "", "", "0.065"]})
        self.assertIn("<h1>uavsim run: proposed, scenario tiny, seed 3</h1>", text)
        leftovers = [n for n in os.listdir(run) if n.startswith(".report")]
        self.assertEqual(leftovers, [])

    def test_policy_colours_come_from_the_registry(self):
        # The registry uavsim passes decides a policy's colour in the plots.
        run = self.path("run")
        make_run(run, "proposed", 3, 0.7342, [12, 30, 25, 0, 18])
        registry = json.dumps([{"name": "proposed", "summary": "s", "colour": "#123456", "paper": True}])
        self.assert_ok(self.report(run, "--policies", registry))
        with open(os.path.join(run, "report", "energy.svg"), encoding="utf-8") as f:
            self.assertIn("#123456", f.read())
        bad = self.report(run, "--policies", "[{\"name\": \"proposed\"}]")
        self.assertEqual(bad.returncode, 2)
        self.assertIn("report: --policies: not a policy registry", bad.stderr)

    def test_without_training(self):
        run = self.path("run")
        make_run(run, "comp1", 1, 0.9, [5, 5, 5])
        self.assert_ok(self.report(run))
        self.assert_plots(os.path.join(run, "report"), SINGLE_PLOTS)
        self.assertFalse(os.path.exists(os.path.join(run, "report", "training.png")))

    def test_the_dead_by_cause(self):
        run = self.path("run")
        summary = make_run(run, "none", 1, 0.5, [3, 4], uavs=4)
        summary["uavs_alive"] = 1
        summary["deaths_by_cause"] = {"battery": 1, "collision": 0, "ground_impact": 0,
                                      "numerical_fault": 0, "unstable_control": 2}
        with open(os.path.join(run, "summary.json"), "w") as f:
            json.dump(summary, f)
        self.assert_ok(self.report(run))
        with open(os.path.join(run, "report.html")) as f:
            rows = table_rows(f.read(), ("figure", "value"))
        self.assertEqual(rows["UAVs alive"], ["1 of 4 (dead: 2 unstable control, 1 battery)"])

    def test_learning_curve(self):
        run = self.path("run")
        make_run(run, "proposed", 1, 0.7, [5, 5])
        points = [{"frames": 50, "test_accuracy": 0.41, "test_loss": 1.2},
                  {"frames": 2000, "test_accuracy": 0.907, "test_loss": 0.3}]
        with open(os.path.join(run, "learning_curve.json"), "w") as f:
            json.dump({"model": "cnn", "test_frames": 900, "points": points}, f)
        self.assert_ok(self.report(run))
        self.assert_plots(os.path.join(run, "report"), SINGLE_PLOTS + ("learning_curve",))
        with open(os.path.join(run, "report.html"), encoding="utf-8") as f:
            text = visible_text(f.read())
        self.assertIn("<h2>Learning curve</h2>", text)
        self.assertIn("Test accuracy of cnn trained on the first n frames of one seeded shuffle of "
                      "the pool, judged on the run's 900 held-out frames", text)

    def test_trained_tower_without_test_result(self):
        # uavsim train writes null for a test accuracy or loss that is not a number.
        run = self.path("run")
        make_run(run, "proposed", 1, 0.7, [10, 20, 30], accuracies=[0.9, 0.92, 0.91])
        def untested(training):
            training["towers"][1]["test_accuracy"] = training["towers"][1]["test_loss"] = None
        edit_json(os.path.join(run, "training.json"), untested)
        self.assert_ok(self.report(run))
        with open(os.path.join(run, "report.html"), encoding="utf-8") as f:
            rows = table_rows(f.read(), ("", "frames", "classes", "test accuracy", "test loss"))
        self.assertEqual(rows["Tower #2"][2:], ["no test result", "—"])
        self.assertEqual(rows["Tower #3"][2:], ["91.0 %", "0.090"])

    def test_totals_computed_when_training_json_lacks_them(self):
        # Accuracies 0.90, 0.92, 0.91: mean 91.0 %, population deviation sqrt(2 / 3) = 0.816
        # points (the sample deviation would be 1.000), mean loss 0.090.
        run = self.path("run")
        make_run(run, "proposed", 1, 0.7, [10, 20, 30], accuracies=[0.9, 0.92, 0.91])
        def without_totals(training):
            for key in ("total_accuracy", "accuracy_std", "total_loss"):
                del training[key]
        edit_json(os.path.join(run, "training.json"), without_totals)
        self.assert_ok(self.report(run))
        with open(os.path.join(run, "report.html"), encoding="utf-8") as f:
            rows = table_rows(f.read(), ("", "frames", "classes", "test accuracy", "test loss"))
        self.assertEqual(rows["Total Accuracy"][2], "91.0 %")
        self.assertEqual(rows["Standard Deviation"][2], "0.816")
        self.assertEqual(rows["Total Loss"][3], "0.090")

    def test_deterministic(self):
        run = self.path("a")
        make_run(run, "proposed", 1, 0.7, [10, 20, 30], accuracies=[0.9, 0.92, 0.91])
        self.assert_ok(self.report(run))
        first = self.snapshot(run)
        self.assert_ok(self.report(run))
        self.assertEqual(self.snapshot(run), first)
        # The same run elsewhere gives the same bytes (no paths or dates in the report).
        copy = self.path("b")
        shutil.copytree(run, copy)
        shutil.rmtree(os.path.join(copy, "report"))
        os.remove(os.path.join(copy, "report.html"))
        self.assert_ok(self.report(copy))
        self.assertEqual(self.snapshot(copy), first)

    def test_replaces_a_stale_report_whole(self):
        run = self.path("run")
        make_run(run, "proposed", 1, 0.7, [10, 20, 30])
        os.makedirs(os.path.join(run, "report"))
        with open(os.path.join(run, "report", "old_plot.png"), "wb") as f:
            f.write(b"stale")
        self.assert_ok(self.report(run))
        self.assertNotIn("old_plot.png", os.listdir(os.path.join(run, "report")))

    def test_removes_the_temporary_folder_a_killed_report_left(self):
        run = self.path("run")
        make_run(run, "proposed", 1, 0.7, [10, 20, 30])
        os.makedirs(os.path.join(run, ".report-tmp-killed", "report"))
        self.assert_ok(self.report(run))
        self.assertEqual(sorted(n for n in os.listdir(run) if n.startswith(".report")), [])


class BadInputTest(ReportTestCase):
    def assert_refused(self, args, path, what):
        before, folders = self.snapshot(self.tmp), self.folders(self.tmp)
        result = self.report(*args)
        self.assertEqual(result.returncode, 2, msg=result.stderr)
        # The path, with the line where a CSV's row is at fault.
        self.assertRegex(result.stderr, "report: " + re.escape(path) + r"(:\d+)?: ")
        self.assertIn(what, result.stderr)
        self.assertEqual(result.stdout, "")
        self.assertEqual(self.snapshot(self.tmp), before, "nothing may be written")
        self.assertEqual(self.folders(self.tmp), folders, "no folder may be made")

    def folders(self, top):
        return sorted(os.path.relpath(os.path.join(root, d), top)
                      for root, dirs, _ in os.walk(top) for d in dirs)

    def test_missing_run_folder(self):
        missing = self.path("no-such-run")
        self.assert_refused([missing], missing, "no such folder")
        self.assertFalse(os.path.exists(missing))

    def test_folder_without_summary(self):
        run = self.path("run")
        make_run(run, "proposed", 1, 0.7, [1, 2])
        os.remove(os.path.join(run, "summary.json"))
        self.assert_refused([run], os.path.join(run, "summary.json"), "no such file")

    def test_incomplete_files(self):
        run = self.path("run")
        make_run(run, "proposed", 1, 0.7, [1, 2], accuracies=[0.9, 0.8])
        summary_path = os.path.join(run, "summary.json")
        with open(summary_path) as f:
            summary = json.load(f)
        del summary["jain_index"]
        with open(summary_path, "w") as f:
            json.dump(summary, f)
        self.assert_refused([run], summary_path, "missing key 'jain_index'")

        shutil.rmtree(run)
        make_run(run, "proposed", 1, 0.7, [1, 2])
        telemetry = edit_lines(os.path.join(run, "telemetry.csv"),
                               lambda lines: [lines[0].replace("energy_j", "energy")] + lines[1:])
        self.assert_refused([run], telemetry, "missing column 'energy_j'")

        shutil.rmtree(run)
        make_run(run, "proposed", 1, 0.7, [1, 2])
        towers = edit_lines(os.path.join(run, "towers.csv"),
                            lambda lines: lines[:4] + lines[5:])  # t_s=300 without tower 1
        self.assert_refused([run], towers, "no row for tower 1 at t_s=300")
        with open(towers, "a") as f:
            f.write("300.000,2,5,1\n")
        self.assert_refused([run], towers, "tower 2, but the run has 2 towers")

        shutil.rmtree(run)
        make_run(run, "proposed", 1, 0.7, [1, 2], accuracies=[0.9, 0.8])
        training_path = os.path.join(run, "training.json")
        with open(training_path) as f:
            training = json.load(f)
        del training["towers"][1]["test_accuracy"]
        with open(training_path, "w") as f:
            json.dump(training, f)
        self.assert_refused([run], training_path, "'test_accuracy'")

    def test_malformed_learning_curve(self):
        run = self.path("run")
        make_run(run, "proposed", 1, 0.7, [1, 2])
        curve = os.path.join(run, "learning_curve.json")
        with open(curve, "w") as f:
            json.dump({"points": [{"frames": 50}]}, f)
        self.assert_refused([run], curve, "point 0")

    def test_compare_with_a_missing_run(self):
        out = self.path("cmp")
        make_comparison(out, {"proposed": [(1, dict(mean_soc=0.7, frames=[1, 2]))],
                              "comp1": [(1, dict(mean_soc=0.8, frames=[1, 2]))]})
        shutil.rmtree(os.path.join(out, "comp1"))
        self.assert_refused(["--compare", out], os.path.join(out, "comp1", "seed1"),
                            "no such folder")
        os.remove(os.path.join(out, "compare.json"))
        self.assert_refused(["--compare", out], os.path.join(out, "compare.json"), "no such file")


class ComparisonTest(ReportTestCase):
    @classmethod
    def setUpClass(cls):
        # The comparison where every finding holds is made once and read by several tests.
        cls.shared = tempfile.mkdtemp(prefix="report_test-")
        cls.true_case = cls.run_comparison_in(cls.shared, TRUE_CASE)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.shared, ignore_errors=True)

    @staticmethod
    def run_comparison_in(top, cases):
        out = os.path.join(top, "cmp")
        summaries = make_comparison(out, cases)
        result = subprocess.run([PYTHON, REPORT, "--compare", out], capture_output=True,
                                text=True, timeout=300)
        if result.returncode != 0:
            raise AssertionError(result.stderr)
        with open(os.path.join(out, "findings.json")) as f:
            findings = json.load(f)
        return out, summaries, findings, {f["id"]: f for f in findings["findings"]}

    def run_comparison(self, cases):
        return self.run_comparison_in(self.tmp, cases)

    def test_files_and_numbers_match_the_summaries(self):
        out, summaries, findings, by_id = self.true_case
        self.assert_plots(os.path.join(out, "plots"), COMPARE_PLOTS + TRAINING_PLOTS)
        text = self.assert_self_contained(os.path.join(out, "report.html"),
                                          os.path.join(out, "plots"), "plots")

        def mean(policy, key):
            return statistics.fmean(s[key] for (p, _), s in summaries.items() if p == policy)
        summary_rows = table_rows(text, (
            "policy", "seeds", "time-average reward", "time-average objective", "final mean SoC",
            "Jain index", "UAVs alive", "frames at towers"))
        self.assertEqual(list(summary_rows), list(TRUE_CASE))
        # Three seeds a policy whose states of charge are 1 point apart: sample deviation 1.
        self.assertEqual({p: row[3] for p, row in summary_rows.items()}, {
            "proposed": "77.0 ± 1.0 %", "comp1": "82.0 ± 1.0 %", "comp2": "61.0 ± 1.0 %",
            "comp3": "51.0 ± 1.0 %"})
        for policy in TRUE_CASE:
            totals = [sum(kw["frames"]) for _, kw in TRUE_CASE[policy]]
            self.assertEqual(summary_rows[policy][0], "3")
            self.assertEqual(summary_rows[policy][6],
                             f"{statistics.fmean(totals):,.0f} ± {statistics.stdev(totals):,.0f}")
        # Finding (a) at 100 minutes: comp1 − proposed in energy per seed is (0.04, 0.05, 0.06) of
        # a battery, so the mean is 0.05 of one and the interval's half-width
        # t(0.975, 2) * 0.01 / sqrt(3) of one, t from the table.
        views = {v["view"]: v for v in by_id["a"]["views"]}
        test = next(t for t in views["100-end"]["tests"] if t["other"] == "proposed")
        battery_kj = CAPACITY_J / 1000
        half = T_975_2 * 0.01 / 3 ** 0.5 * battery_kj
        self.assertEqual(test["n"], 3)
        self.assertAlmostEqual(test["mean"], 0.05 * battery_kj, places=4)
        self.assertAlmostEqual(test["low"], 0.05 * battery_kj - half, places=3)
        self.assertAlmostEqual(test["high"], 0.05 * battery_kj + half, places=3)
        # At 60 minutes the energies have fallen 60 % of the way: the same, scaled by 0.6; averaged
        # over 0-60 minutes, by 0.3.
        for view, scale in (("60-end", 0.6), ("60-curve", 0.3)):
            test = next(t for t in {v["view"]: v for v in by_id["a"]["views"]}[view]["tests"]
                        if t["other"] == "proposed")
            self.assertAlmostEqual(test["mean"], scale * 0.05 * battery_kj, places=3)
        # Finding (b)'s margin on energy at 100 minutes: a third of comp1's distance to comp3.
        energy = next(t for t in {v["view"]: v for v in by_id["b"]["views"]}["100-end"]["tests"]
                      if t["figure"] == "energy")
        self.assertAlmostEqual(energy["margin"], (0.82 - 0.51) / 3 * battery_kj, places=3)
        # Finding (d) on the trained towers: proposed's spread minus comp1's, every seed alike.
        d = by_id["d"]["views"][0]["tests"]
        spread = {p: 100 * statistics.pstdev(TRUE_CASE[p][0][1]["accuracies"]) for p in
                  ("proposed", "comp1")}
        self.assertAlmostEqual(next(t for t in d if t["other"] == "comp1")["mean"],
                               spread["proposed"] - spread["comp1"], places=6)
        # The training table has the paper's rows and a column per policy.
        training_rows = table_rows(text, ("Method", "proposed", "comp1", "comp2", "comp3"))
        self.assertEqual(list(training_rows), [f"Tower #{i}" for i in range(1, 6)] + [
            "Total Accuracy", "Standard Deviation", "Total Loss"])
        # comp3's tower 5 was trained on seeds 2 and 3 only, at 90 % both; proposed's tower 1
        # scored 95.1, 95.2 and 95.0 % on the three seeds: mean 95.1, sample deviation 0.1.
        self.assertEqual(training_rows["Tower #5"][3], "90.0 ± 0.0 % (2 of 3 seeds)")
        self.assertEqual(training_rows["Tower #1"][0], "95.1 ± 0.1 %")
        self.assertEqual(findings["policies"], ["proposed", "comp1", "comp2", "comp3"])

    def test_findings_reproduced(self):
        _, _, findings, by_id = self.true_case
        for key in "abcde":
            self.assertEqual(by_id[key]["status"], "reproduced", by_id[key]["text"])
            for view in by_id[key]["views"]:
                self.assertEqual(view["status"], "reproduced", (key, view))
        self.assertEqual([v["view"] for v in by_id["a"]["views"]],
                         ["60-end", "60-curve", "100-end", "100-curve"])
        self.assertEqual([v["view"] for v in by_id["e"]["views"]], ["trained"])
        self.assertEqual((findings["seeds"], findings["reward"]), (3, "normalized"))

    def test_findings_not_reproduced(self):
        out, _, _, by_id = self.run_comparison(FALSE_CASE)
        for key in "abcde":
            self.assertEqual(by_id[key]["status"], "not reproduced", by_id[key]["text"])
            self.assertTrue(by_id[key]["text"].startswith("Not reproduced"))
        with open(os.path.join(out, "report.html"), encoding="utf-8") as f:
            text = visible_text(f.read())
        self.assertIn("Of 5 findings: 5 not reproduced.", text)
        # comp1 − comp2 in energy at 100 minutes, every seed: (0.40 - 0.90) of a battery.
        self.assertIn(f"{-0.5 * CAPACITY_J / 1000:+,.2f} kJ", text)

    def test_findings_with_one_seed_are_inconclusive(self):
        one_seed = {p: runs[:1] for p, runs in TRUE_CASE.items()}
        _, _, _, by_id = self.run_comparison(one_seed)
        for key in "abcde":
            self.assertEqual(by_id[key]["status"], "inconclusive", by_id[key]["text"])

    def test_findings_not_checked(self):
        # Without comp1, comp2 and any training, and with runs of 30 minutes, nothing is decided.
        cases = {"proposed": [(1, dict(mean_soc=0.7, frames=[10, 10, 10], duration_s=1800))],
                 "comp3": [(1, dict(mean_soc=0.5, frames=[30, 0, 0], duration_s=1800))]}
        out, _, _, by_id = self.run_comparison(cases)
        for key in "abcde":
            self.assertEqual(by_id[key]["status"], "not checked", by_id[key]["text"])
        self.assertIn("comp1 is not in this comparison", by_id["a"]["text"])
        self.assertIn("the runs of comp3 end before 60 min", by_id["c"]["text"])
        self.assertIn("no training for proposed", by_id["d"]["text"])
        self.assert_plots(os.path.join(out, "plots"), COMPARE_PLOTS)
        self.assertFalse(os.path.exists(os.path.join(out, "plots", "training_curves.png")))

    def test_deterministic(self):
        out = os.path.join(self.tmp, "cmp")
        shutil.copytree(self.true_case[0], out)  # elsewhere, and made again over the copy
        first = self.snapshot(self.true_case[0])
        self.assert_ok(self.report("--compare", out))
        self.assertEqual(self.snapshot(out), first)


def make_sweep(out_dir, objectives):
    """A sweep folder as `uavsim sweep` writes it, shrunk: objectives[(grid value, policy)] is the
    time-average objective of each seed's run, in seed order; grid key fleet.cruise_speed_mps."""
    rows, header = [], ("point,policy,seed,fleet.cruise_speed_mps,status,error,uavs_alive,"
                        "time_average_objective,mean_soc")
    grid_values = sorted({g for g, _ in objectives}, key=float)
    policies = list(dict.fromkeys(p for _, p in objectives))
    for g, speed in enumerate(grid_values):
        for policy in policies:
            for seed, objective in enumerate(objectives[(speed, policy)], start=1):
                point = f"g{g}-{policy}-s{seed}"
                make_run(os.path.join(out_dir, "runs", point), policy, seed, mean_soc=0.5 + 0.1 * seed,
                         frames=[10, 20])
                rows.append(f"{point},{policy},{seed},{speed},ok,,2,{objective},{0.5 + 0.1 * seed}")
    with open(os.path.join(out_dir, "results.csv"), "w") as f:
        f.write(header + "\n" + "\n".join(rows) + "\n")
    with open(os.path.join(out_dir, "sweep.toml"), "w") as f:
        f.write("[sweep]\nname = 'tiny'\nscenario = 'paper'\n"
                f"policies = [{', '.join(repr(p) for p in policies)}]\nseeds = [1, 2, 3]\n"
                f"\n[sweep.grid]\n\"fleet.cruise_speed_mps\" = [{', '.join(grid_values)}]\n")


class SweepReportTest(ReportTestCase):
    # Student's t for a two-sided 95 % interval, from its table: 4.303 for 2 degrees of freedom,
    # 12.706 for 1.
    T2, T1 = 4.3027, 12.706

    def test_intervals_are_students_over_the_seeds(self):
        out = os.path.join(self.tmp, "sweep")
        make_sweep(out, {("15.0", "proposed"): [0.5, 0.6, 0.7], ("15.0", "comp3"): [0.2, 0.2, 0.5],
                         ("20.0", "proposed"): [0.6, 0.6, 0.6], ("20.0", "comp3"): [0.1, 0.4, 0.4]})
        self.assert_ok(self.report("--sweep", out))
        with open(os.path.join(out, "statistics.csv")) as f:
            rows = {(r["grid_point"], r["policy"], r["figure"]): r for r in csv.DictReader(f)}
        # mean 0.6, s = 0.1: half-width t s / sqrt(3)
        cell = rows[("g0", "proposed", "time_average_objective")]
        self.assertAlmostEqual(float(cell["mean"]), 0.6, places=12)
        self.assertAlmostEqual(float(cell["ci95_half_width"]), self.T2 * 0.1 / 3 ** 0.5, places=4)
        self.assertEqual(cell["n"], "3")
        self.assertEqual(cell["fleet.cruise_speed_mps"], "15.0")
        # mean 0.3, s = sqrt(0.03) = 0.17321
        cell = rows[("g0", "comp3", "time_average_objective")]
        self.assertAlmostEqual(float(cell["ci95_half_width"]), self.T2 * 0.03 ** 0.5 / 3 ** 0.5, places=4)
        self.assertAlmostEqual(float(rows[("g1", "proposed", "time_average_objective")]["ci95_half_width"]), 0.0)
        self.assertAlmostEqual(float(rows[("g1", "proposed", "mean_soc")]["mean"]), 0.7, places=12)
        with open(os.path.join(out, "report.html")) as f:
            page = f.read()
        self.assertIn("0.6 ± 0.25", visible_text(page))
        self.assert_plots(os.path.join(out, "plots"), ("figures", "energy_bands", "data_bands"))
        self.assert_self_contained(os.path.join(out, "report.html"), os.path.join(out, "plots"), "plots")

    def test_the_half_width_with_two_seeds_and_none_with_one(self):
        report = load_report_module()
        mean, half = report.mean_ci([1.0, 3.0])  # s = sqrt(2)
        self.assertEqual(mean, 2.0)
        self.assertAlmostEqual(half, self.T1 * 2 ** 0.5 / 2 ** 0.5, places=2)
        mean, half = report.mean_ci([4.0])
        self.assertEqual(mean, 4.0)
        self.assertTrue(half != half)  # NaN: no interval from one seed

    def test_a_folder_that_is_not_a_sweep_is_bad_input(self):
        out = os.path.join(self.tmp, "empty")
        os.makedirs(out)
        r = self.report("--sweep", out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("sweep.toml: no such file", r.stderr)


def run_of(policy, seed, energy_kj, frames, duration_s=6000.0, average_kj=None, spread=None,
           accuracy=None):
    """A run as check_findings reads one: energy falling linearly from `start` (set so that the
    average over the run is average_kj, or from energy_kj itself: flat) to energy_kj, the towers'
    frames from the start, and a training with that accuracy and spread."""
    start = energy_kj if average_kj is None else 2 * average_kj - energy_kj
    training = None if accuracy is None else {"total_accuracy": accuracy, "accuracy_std": spread}
    return {"policy": policy, "seed": seed,
            "summary": {"sim_time_s": duration_s, "reward": "paper"},
            "energy": {"t_s": [0.0, duration_s], "mean_j": [1000 * start, 1000 * energy_kj]},
            "towers": {"t_s": [0.0], "frames": [[f] for f in frames]},
            "training": training}


class CheckFindingsTest(unittest.TestCase):
    """The findings' logic on its own (scripts/report loaded as a module)."""

    @classmethod
    def setUpClass(cls):
        cls.report = load_report_module()

    def findings(self, runs):
        return {f["id"]: f for f in self.report.check_findings(runs)["findings"]}

    @staticmethod
    def finding_test(finding, view, other=None, figure=None):
        tests = {v["view"]: v for v in finding["views"]}[view]["tests"]
        return next(t for t in tests if other in (None, t["other"]) and figure in (None, t["figure"]))

    def test_the_interval_is_students_on_the_paired_differences(self):
        # comp1 − proposed per seed: 2, 4 and 9 kJ; mean 5, sample deviation sqrt(13).
        runs = [run_of("comp1", k, 100 + d, [10, 10]) for k, d in ((1, 2), (2, 4), (3, 9))]
        runs += [run_of("proposed", k, 100, [10, 10]) for k in (1, 2, 3)]
        test = self.finding_test(self.findings(runs)["a"], "100-end", "proposed")
        half = T_975_2 * 13 ** 0.5 / 3 ** 0.5
        self.assertEqual(test["n"], 3)
        self.assertAlmostEqual(test["mean"], 5.0)
        self.assertAlmostEqual(test["low"], 5.0 - half, places=3)
        self.assertAlmostEqual(test["high"], 5.0 + half, places=3)
        self.assertEqual(test["status"], "inconclusive")  # 5 ± 8.96 holds zero

    def test_an_interval_across_zero_is_inconclusive_and_one_wholly_below_is_not(self):
        runs = [run_of("comp1", k, 100 + d, [10, 10]) for k, d in ((1, -3), (2, 1), (3, 5))]
        runs += [run_of("proposed", k, 100, [10, 10]) for k in (1, 2, 3)]
        self.assertEqual(self.findings(runs)["a"]["status"], "inconclusive")
        runs = [run_of("comp1", k, 100 - d, [10, 10]) for k, d in ((1, 3), (2, 4), (3, 5))]
        runs += [run_of("proposed", k, 100, [10, 10]) for k in (1, 2, 3)]
        self.assertEqual(self.findings(runs)["a"]["status"], "not reproduced")

    def test_one_seed_gives_no_interval(self):
        runs = [run_of("comp1", 1, 120, [10, 10]), run_of("proposed", 1, 100, [10, 10])]
        test = self.finding_test(self.findings(runs)["a"], "100-end", "proposed")
        self.assertEqual((test["n"], test["low"], test["high"]), (1, None, None))
        self.assertEqual(test["status"], "inconclusive")

    def test_close_is_a_third_of_the_way_to_the_farthest_other_policy(self):
        # On energy comp1 has 100 kJ, comp3 70 and comp2 85: the margin is 10 kJ, whichever
        # side proposed is on. proposed 9.5 kJ below on three seeds is close; 10.5 is not.
        def case(gap, scatter=0.0):
            runs = []
            for k, d in ((1, -0.2), (2, 0.0), (3, 0.2)):
                runs += [run_of("comp1", k, 100 + d, [10, 10]),
                         run_of("comp2", k, 85, [10, 10]),
                         run_of("comp3", k, 70, [10, 10]),
                         run_of("proposed", k, 100 - gap + d + scatter * (k - 2), [10, 10])]
            return self.finding_test(self.findings(runs)["b"], "100-end", "comp1", "energy")
        inside, outside = case(9.5), case(10.5)
        self.assertAlmostEqual(inside["margin"], 10.0)
        self.assertEqual(inside["status"], "reproduced")
        self.assertEqual(outside["status"], "not reproduced")
        # -9 ± 4.97 kJ (differences -11, -9, -7) reaches past the margin's -10: inconclusive.
        self.assertEqual(case(9.0, scatter=2.0)["status"], "inconclusive")

    def test_the_curve_can_disagree_with_the_end(self):
        # comp1 ends 5 kJ above proposed but spends the run 20 kJ below it on average.
        runs = []
        for k, d in ((1, -0.5), (2, 0.0), (3, 0.5)):
            runs += [run_of("comp1", k, 105 + d, [10, 10], average_kj=120 + d),
                     run_of("proposed", k, 100, [10, 10], average_kj=140)]
        a = self.findings(runs)["a"]
        statuses = {v["view"]: v["status"] for v in a["views"]}
        self.assertEqual(statuses["100-end"], "reproduced")
        self.assertEqual(statuses["100-curve"], "not reproduced")
        self.assertEqual(a["status"], "not reproduced")
        # At 60 minutes each line is 60 % of the way from its start (2 average - end) to its end.
        self.assertAlmostEqual(self.finding_test(a, "60-end", "proposed")["mean"],
                               (2 * 120 - 105 + 0.6 * (105 - 2 * 120 + 105))
                               - (2 * 140 - 100 + 0.6 * (100 - 2 * 140 + 100)))

    def test_runs_shorter_than_a_horizon_are_judged_at_the_one_they_reach(self):
        runs = []
        for k, d in ((1, 3), (2, 4), (3, 5)):
            runs += [run_of("comp1", k, 100 + d, [10, 10], duration_s=4000),
                     run_of("proposed", k, 100, [10, 10], duration_s=4000)]
        a = self.findings(runs)["a"]
        statuses = {v["view"]: v["status"] for v in a["views"]}
        self.assertEqual(statuses, {"60-end": "reproduced", "60-curve": "reproduced",
                                    "100-end": "not checked", "100-curve": "not checked"})
        self.assertEqual(a["status"], "reproduced")
        self.assertIn("the runs of comp1 end before 100 min",
                      self.finding_test(a, "100-end")["reason"])

    def test_only_the_papers_policies_count(self):
        # A better policy outside the paper's four does not overturn finding (a).
        runs = []
        for k, d in ((1, 3), (2, 4), (3, 5)):
            runs += [run_of("comp1", k, 100 + d, [10, 10]), run_of("proposed", k, 100, [10, 10]),
                     run_of("exact", k, 200, [10, 10])]
        a = self.findings(runs)["a"]
        self.assertEqual(a["status"], "reproduced")
        self.assertNotIn("exact", [t["other"] for v in a["views"] for t in v["tests"]])

    def test_evenness_and_data_come_from_the_towers_frames(self):
        # comp3's towers hold 30 and 0 frames, proposed's 15 and 15: Jain 0.5 against 1.
        runs = []
        for k in (1, 2, 3):
            runs += [run_of("comp3", k, 50 + k, [30, 0]), run_of("proposed", k, 100, [15, 15])]
        c = self.findings(runs)["c"]
        evenness = self.finding_test(c, "100-end", "proposed", "evenness")
        self.assertAlmostEqual(evenness["mean"], -0.5)
        self.assertEqual(c["status"], "reproduced")

    def test_accuracy_findings_need_training(self):
        runs = []
        for k, d in ((1, 0.03), (2, 0.04), (3, 0.05)):
            runs += [run_of("proposed", k, 100, [10, 10], accuracy=0.95, spread=0.2),
                     run_of("comp1", k, 100, [10, 10], accuracy=0.95 - d, spread=0.5 + d)]
        by_id = self.findings(runs)
        self.assertEqual(by_id["d"]["status"], "reproduced")
        # (e) holds where it can be judged, proposed above comp1, but comp2 and comp3 are absent.
        e = by_id["e"]["views"][0]
        self.assertEqual([t["status"] for t in e["tests"]],
                         ["reproduced", "not checked", "not checked", "not checked"])
        self.assertEqual(by_id["e"]["status"], "not checked")
        self.assertIn("comp3 is not in this comparison", e["tests"][1]["reason"])
        for run in runs:
            run["training"] = None
        by_id = self.findings(runs)
        self.assertEqual(by_id["d"]["status"], "not checked")
        self.assertIn("no training for proposed", by_id["d"]["text"])


if __name__ == "__main__":
    unittest.main(verbosity=2)
