"""The Python module against the command line (docs/python.md).

Usage: python_test.py AEROSENS_BINARY SOURCE_DIR WORK_DIR, with the built module on PYTHONPATH.
run() must return the very dict of `aerosens run --json`, simulate() the columns of the CSV of
`aerosens simulate`, bad input must raise ValueError with the command line's message, and the long
calls must release the GIL.
"""
import csv
import json
import math
import pathlib
import re
import shutil
import subprocess
import sys
import threading
import time
import unittest

import numpy as np

import aerosens

AEROSENS, SOURCE, WORK = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])


def short_scenario(name, duration_s, extra=""):
    """configs/scenarios/steady.yaml with duration_s replaced, written into WORK/scenarios/."""
    text = (SOURCE / "configs/scenarios/steady.yaml").read_text()
    text, n = re.subn(r"(?m)^  duration_s: *90 ", f"  duration_s: {duration_s} ", text)
    assert n == 1, "could not shorten configs/scenarios/steady.yaml"
    path = WORK / "scenarios" / name
    path.write_text(text + extra)
    return path


def cli(*args):
    return subprocess.run([AEROSENS, *map(str, args)], capture_output=True, text=True)


class Module(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(WORK, ignore_errors=True)
        # The scenarios name their aircraft, sensors and estimator as ../<dir>/<file>.yaml.
        shutil.copytree(SOURCE / "configs", WORK)
        cls.scenario = short_scenario("steady_20s.yaml", 20)

    def test_version(self):
        out = cli("--version").stdout
        self.assertIn(f"aerosens {aerosens.__version__} ", out)

    def test_run_equals_the_command_line(self):
        for errors, flags in [
            (None, []),
            ({"CL0": 0.05}, ["--error", "CL0=0.05"]),
            ({"CD0": "-10%", "CLalpha": -0.2}, ["--error", "CD0=-10%", "--error", "CLalpha=-0.2"]),
        ]:
            with self.subTest(errors=errors):
                got = aerosens.run(self.scenario, seed=3, errors=errors)
                proc = cli("run", self.scenario, "--seed", 3, *flags, "--json")
                self.assertEqual(proc.returncode, 0, proc.stderr)
                self.assertEqual(got, json.loads(proc.stdout))
                self.assertEqual(set(got["estimators"]),
                                 {"direct", "ekf", "ekf_amae", "ekf_offsets", "ekf_offsets_amae"})
                self.assertTrue(math.isfinite(got["estimators"]["ekf"]["rmse_hspeed"]))

    def test_run_options_equal_the_command_line(self):
        aircraft = WORK / "aircraft/skywalker_x8.yaml"
        got = aerosens.run(str(self.scenario), seed=1, estimator_aircraft=aircraft,
                           settling_time_s=5.0)
        proc = cli("run", self.scenario, "--estimator-aircraft", aircraft, "--settling-time", 5,
                   "--json")
        self.assertEqual(got, json.loads(proc.stdout))
        # A different error gives different numbers (the comparison above can fail).
        other = aerosens.run(self.scenario, seed=1, errors={"CL0": 0.1})
        self.assertNotEqual(other, aerosens.run(self.scenario, seed=1))

    def test_simulate_equals_the_csv(self):
        columns = aerosens.simulate(self.scenario, seed=2)
        log = WORK / "log.csv"
        proc = cli("simulate", self.scenario, "--seed", 2, "-o", log)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        with log.open() as f:
            rows = list(csv.reader(line for line in f if not line.startswith("#")))
        header, rows = rows[0], rows[1:]
        self.assertEqual(list(columns), header)
        self.assertIn("t_s", columns)
        for i, name in enumerate(header):
            expected = np.array([float(r[i]) if r[i] else math.nan for r in rows])
            array = columns[name]
            self.assertIsInstance(array, np.ndarray)
            self.assertEqual(array.dtype, np.float64)
            self.assertTrue(np.array_equal(array, expected, equal_nan=True), name)
        self.assertTrue(np.all(np.diff(columns["t_s"]) > 0))

    def test_bad_input_is_a_value_error_with_the_cli_message(self):
        bad = short_scenario("bad_key.yaml", 20, "no_such_key: 1\n")
        with self.assertRaises(ValueError) as raised:
            aerosens.run(bad)
        proc = cli("run", bad)
        self.assertEqual(proc.returncode, 2)
        self.assertEqual(proc.stderr.strip(), "aerosens: error: " + str(raised.exception))
        self.assertRegex(str(raised.exception), r"bad_key\.yaml:\d+")
        with self.assertRaises(ValueError) as raised:
            aerosens.simulate(bad)
        self.assertRegex(str(raised.exception), r"bad_key\.yaml:\d+")
        with self.assertRaises(ValueError):
            aerosens.run(self.scenario, errors={"NoSuchCoefficient": 0.1})
        with self.assertRaises(ValueError):
            aerosens.run(self.scenario, seed=-1)
        with self.assertRaises(TypeError):
            aerosens.run(self.scenario, errors=["CL0=0.1"])

    def test_long_calls_release_the_gil(self):
        # A thread spins during each call; holding the GIL, the call would stop it for the whole
        # call (its longest gap would be the call's duration), releasing it, for a few ms at most.
        steady = WORK / "scenarios/steady.yaml"
        for name, call in [("simulate", lambda: aerosens.simulate(steady)),
                           ("run", lambda: aerosens.run(steady))]:
            with self.subTest(call=name):
                stop = threading.Event()
                worst_gap = []

                def spin():
                    last, worst = time.perf_counter(), 0.0
                    while not stop.is_set():
                        now = time.perf_counter()
                        worst, last = max(worst, now - last), now
                    worst_gap.append(worst)

                spinner = threading.Thread(target=spin)
                spinner.start()
                time.sleep(0.02)
                start = time.perf_counter()
                call()
                duration = time.perf_counter() - start
                stop.set()
                spinner.join()
                self.assertGreater(duration, 0.05, "the call is too short to tell")
                self.assertLess(worst_gap[0], 0.5 * duration)

if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
