"""Tests of ezlift's figure tools (tools/figures): every figure rendered from a fixed scenario and
path, valid and non-trivial PNG/SVG, positions checked against independent integration and
against the C++ library (`ezlift sample`, the path file's waypoints), Monte Carlo summaries
recomputed by hand, bad inputs and a missing matplotlib.

Run by ctest (tests/CMakeLists.txt) as: python3 -B test_figures.py, with EZLIFT_BINARY (the
ezlift binary), EZLIFT_TEST_DATA_DIR (tests/data) and EZLIFT_FIGURES_DIR (tools/figures) set.
"""

import csv
import io
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

FIG_DIR = os.environ.get("EZLIFT_FIGURES_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "tools", "figures"))
DATA = os.environ.get("EZLIFT_TEST_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "data"))
EZ = os.environ.get("EZLIFT_BINARY")
SCRIPT = os.path.join(FIG_DIR, "ezlift_figures.py")
sys.path.insert(0, FIG_DIR)

import numpy as np  # noqa: E402

from ezlift_figures import cli, errors, model, montecarlo, snapshots, style  # noqa: E402

SCENARIO = os.path.join(DATA, "figures", "scenario_6zones.json")
PATH = os.path.join(DATA, "figures", "path_6zones.json")
TRIALS = os.path.join(DATA, "figures", "montecarlo")
SVG_NS = "{http://www.w3.org/2000/svg}"


def read_text(file_path):
    with open(file_path, encoding="utf-8") as f:
        return f.read()


def write_text(file_path, text):
    with open(file_path, "w", encoding="utf-8") as f:
        f.write(text)


def png_size(file_path):
    """(width, height) from a PNG's signature and IHDR chunk; raises AssertionError otherwise."""
    with open(file_path, "rb") as f:
        head = f.read(33)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{file_path}: not a PNG signature"
    length, kind = struct.unpack(">I4s", head[8:16])
    assert kind == b"IHDR" and length == 13, f"{file_path}: first chunk is not IHDR"
    return struct.unpack(">II", head[16:24])


def svg_ids(file_path):
    """{id: element} of a parsed SVG (raises on invalid XML)."""
    root = ET.parse(file_path).getroot()
    assert root.tag == SVG_NS + "svg"
    return {e.get("id"): e for e in root.iter() if e.get("id")}


def has_path(element):
    """The element draws something: a <path>, or a <use> of a marker path."""
    return any(e.tag in (SVG_NS + "path", SVG_NS + "use") for e in element.iter())


def rk4_state(path, speed, t, steps_per_unit=20000):
    """Independent integration of x' = v cos psi, y' = v sin psi, psi' = u(t) (RK4 on each
    segment, u piecewise constant) up to time t: checks the closed form, not a copy of it."""
    x, y, psi = path.start
    remaining = t
    for seg in path.segments:
        dt_seg = seg.length / speed
        h_total = min(dt_seg, remaining)
        u = speed * path.curvature(seg.turn)
        n = max(1, int(h_total * steps_per_unit))
        h = h_total / n
        for _ in range(n):
            def f(p):
                return speed * math.cos(p), speed * math.sin(p), u
            k1 = f(psi)
            k2 = f(psi + 0.5 * h * k1[2])
            k3 = f(psi + 0.5 * h * k2[2])
            k4 = f(psi + h * k3[2])
            x += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            y += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            psi += h * u
        remaining -= h_total
        if remaining <= 0:
            break
    return x, y, psi


class ModelTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scenario = model.load_scenario(SCENARIO)
        cls.path = model.load_path(PATH)

    def test_junctions_equal_the_cpp_waypoints(self):
        wp = self.path.waypoints
        js = self.path.junctions()
        self.assertEqual(len(wp), len(js))
        for a, b in zip(wp, js):
            for u, v in zip(a, b):
                self.assertAlmostEqual(u, v, delta=1e-12)

    def test_closed_form_matches_rk4(self):
        total = self.path.length / self.scenario.speed
        for frac in (0.0, 0.13, 0.5, 0.77, 1.0):
            t = frac * total
            got = model.state_at_time(self.path, self.scenario.speed, t)
            want = rk4_state(self.path, self.scenario.speed, t)
            for u, v in zip(got, want):
                self.assertAlmostEqual(u, v, delta=1e-9)

    def test_path_ends_at_goal(self):
        x, y, psi = self.path.state_at(self.path.length)
        self.assertAlmostEqual(x, self.scenario.goal[0], delta=1e-9)
        self.assertAlmostEqual(y, self.scenario.goal[1], delta=1e-9)
        self.assertAlmostEqual(math.cos(psi - self.scenario.goal[2]), 1.0, delta=1e-12)

    def test_dynamic_ez_meets_obstacle_slice_on_the_line_of_sight(self):
        # Paper Fig. 2's "+" markers: the dynamic EZ (polar sweep with the aircraft's lambda, xi)
        # and the heading-plane obstacle cross-section both pass through the point at distance
        # rho_max in the direction lambda.
        z = self.scenario.zones[0]
        for (x, y, psi) in [(0.1, 0.2, 0.3), (0.9, 0.9, -2.0), (0.5, 0.2, 4.0)]:
            lam = model.line_of_sight(z, x, y)
            rho_max = float(z.threat_range(psi - lam))
            xi = model.relative_bearing(z, x, y, psi)
            self.assertAlmostEqual(rho_max, z.r_max * (math.cos(xi) + 1) / 2, delta=1e-15)
            n = 3600
            dyn = model.dynamic_ez_curve(z, x, y, psi, n=n + 1)
            sl = model.heading_slice_curve(z, psi, n=n + 1)
            k = int(round((lam % (2 * math.pi)) / (2 * math.pi) * n))
            th = 2 * math.pi * k / n
            want = (z.cx + float(z.threat_range(psi - th)) * math.cos(th), z.cy + float(z.threat_range(psi - th)) * math.sin(th))
            self.assertAlmostEqual(sl[k][0], want[0], delta=1e-12)
            self.assertAlmostEqual(sl[k][1], want[1], delta=1e-12)
            # the dynamic EZ's radius peaks at theta = lambda with value rho_max
            radii = [math.hypot(p[0] - z.cx, p[1] - z.cy) for p in dyn]
            self.assertAlmostEqual(max(radii), rho_max, delta=rho_max * 1e-5)
            self.assertAlmostEqual(radii[k], rho_max, delta=rho_max * 1e-5 + 1e-12)

    def test_planned_path_is_outside_every_dynamic_ez(self):
        for x, y, psi in self.path.sample(0.002):
            for z in self.scenario.zones:
                self.assertFalse(bool(model.threatened(z, x, y, psi)))

    def test_turn_rate_profile(self):
        times, rates = self.path.turn_rate_profile(self.scenario.speed)
        umax = self.scenario.speed / self.path.turn_radius
        self.assertEqual(len(rates), len(self.path.segments))
        for seg, u in zip(self.path.segments, rates):
            self.assertEqual(u, {"L": umax, "S": 0.0, "R": -umax}[seg.turn])
        self.assertAlmostEqual(times[-1], self.path.length / self.scenario.speed, delta=1e-12)
        self.assertTrue(all(b >= a for a, b in zip(times, times[1:])))


class RenderTest(unittest.TestCase):
    """Renders every figure once (the lifted view from the meshes `ezlift mesh` exports)."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ezlift-figtest-")
        cls.scenario = model.load_scenario(SCENARIO)
        cls.path = model.load_path(PATH)
        cls.n = len(cls.scenario.zones)
        mesh = None
        if EZ:
            mesh = os.path.join(cls.tmp, "zones.obj")
            subprocess.run([EZ, "mesh", "--scenario", SCENARIO, "--output", mesh, "--max-error", "2e-2", "-q"], check=True)
        cls.mesh = mesh
        cls.out = os.path.join(cls.tmp, "figs")
        cls.written = cli.run_all(SCENARIO, PATH, cls.out, mesh)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_binary_available(self):
        self.assertTrue(EZ and os.access(EZ, os.X_OK), "EZLIFT_BINARY must name the ezlift binary")

    def test_every_file_is_written_and_valid(self):
        names = sorted(os.listdir(self.out))
        want = sorted([f"{n}.{e}" for n in cli.FIGURES for e in ("png", "svg")] + ["snapshots.json"])
        self.assertEqual(names, want)  # and no temporary file left
        for n in cli.FIGURES:
            w, h = png_size(os.path.join(self.out, n + ".png"))
            self.assertGreater(w, 300)
            self.assertGreater(h, 200)
            svg_ids(os.path.join(self.out, n + ".svg"))

    def test_plan_view_svg(self):
        ids = svg_ids(os.path.join(self.out, "plan_view.svg"))
        for i in range(self.n):
            self.assertTrue(has_path(ids[f"rmax_{i}"]), f"rmax_{i}")
            for k in range(4):
                self.assertTrue(has_path(ids[f"ez_{i}_t{k}"]))
        self.assertFalse(f"rmax_{self.n}" in ids)
        for key in ("trajectory", "domain", "start", "goal", "start_heading", "goal_heading"):
            self.assertTrue(has_path(ids[key]), key)
        text = read_text(os.path.join(self.out, "plan_view.svg"))
        self.assertIn("x [LU]", text)
        self.assertIn("y [LU]", text)
        self.assertIn("dynamic EZ at t = ", text)

    def test_lifted_view_svg(self):
        ids = svg_ids(os.path.join(self.out, "lifted_view.svg"))
        zones = [k for k in ids if re.fullmatch(r"ez_\d+", k)]
        self.assertEqual(len(zones), self.n)
        for z in zones:
            self.assertGreater(sum(1 for e in ids[z].iter() if e.tag == SVG_NS + "path"), 20)
        self.assertTrue(has_path(ids["trajectory"]))
        text = read_text(os.path.join(self.out, "lifted_view.svg"))
        self.assertIn("ψ [rad]", text)
        self.assertIn("zone meshes" if self.mesh else "exact surface", text)

    def test_heading_slices_svg(self):
        ids = svg_ids(os.path.join(self.out, "heading_slices.svg"))
        for p in range(4):
            for i in range(self.n):
                self.assertTrue(has_path(ids[f"slice_{p}_ez_{i}"]))
            self.assertIn(f"field_{p}", ids)
        text = read_text(os.path.join(self.out, "heading_slices.svg"))
        for name in ("ψ = 0 rad", "ψ = π/2 rad", "ψ = π rad", "ψ = 3π/2 rad"):
            self.assertIn(name, text)

    def test_vector_field_avoids_obstacles(self):
        from ezlift_figures import heading_slices
        for psi in heading_slices.HEADINGS:
            fx, fy = heading_slices.field_points(self.scenario, psi)
            self.assertGreater(len(fx), 50)
            for z in self.scenario.zones:
                self.assertFalse(model.threatened(z, fx, fy, psi).any())

    def test_snapshots_svg(self):
        ids = svg_ids(os.path.join(self.out, "snapshots.svg"))
        for k in range(8):
            for key in (f"aircraft_{k}", f"heading_{k}", f"trajectory_{k}"):
                self.assertTrue(has_path(ids[key]), key)
            self.assertIn(f"time_{k}", ids)
            for i in range(self.n):
                self.assertTrue(has_path(ids[f"snap_{k}_ez_{i}"]))

    def test_turn_rate_svg(self):
        ids = svg_ids(os.path.join(self.out, "turn_rate.svg"))
        self.assertTrue(has_path(ids["turn_rate"]))
        text = read_text(os.path.join(self.out, "turn_rate.svg"))
        self.assertIn("t [TU]", text)
        self.assertIn("u [rad/TU]", text)

    def test_snapshot_panels_match_integration(self):
        """The drawn aircraft markers (read back from the figure's artists) and snapshots.json
        sit where the path is at t_k = k T / 7: RK4 integration and the C++ library agree."""
        fig = snapshots.draw(self.scenario, self.path)
        total = self.path.length / self.scenario.speed
        drawn = []
        for ax in fig.axes:
            for line in ax.get_lines():
                gid = line.get_gid() or ""
                if gid.startswith("aircraft_"):
                    drawn.append((int(gid.split("_")[1]), float(line.get_xdata()[0]), float(line.get_ydata()[0])))
            for txt in ax.texts:
                if (txt.get_gid() or "").startswith("time_"):
                    k = int(txt.get_gid().split("_")[1])
                    self.assertEqual(txt.get_text(), f"t = {total * k / 7:.3f} TU")
        style.plt.close(fig)
        self.assertEqual(sorted(k for k, _, _ in drawn), list(range(8)))
        cpp = None
        if EZ:
            res = subprocess.run([EZ, "sample", "--scenario", SCENARIO, "--path", PATH, "--count", "8"],
                                 check=True, capture_output=True, text=True)
            cpp = [dict((k, float(v)) for k, v in row.items()) for row in csv.DictReader(io.StringIO(res.stdout))]
            self.assertEqual(len(cpp), 8)
        doc = json.loads(read_text(os.path.join(self.out, "snapshots.json")))
        for k, x, y in sorted(drawn):
            t = total * k / 7
            rx, ry, rpsi = rk4_state(self.path, self.scenario.speed, t)
            self.assertAlmostEqual(x, rx, delta=1e-9)
            self.assertAlmostEqual(y, ry, delta=1e-9)
            snap = doc["snapshots"][k]
            self.assertAlmostEqual(snap["t"], t, delta=1e-12)
            self.assertAlmostEqual(snap["state"][2], rpsi, delta=1e-9)
            if cpp is not None:
                self.assertAlmostEqual(cpp[k]["t"], t, delta=1e-12)
                self.assertAlmostEqual(x, cpp[k]["x"], delta=1e-12)
                self.assertAlmostEqual(y, cpp[k]["y"], delta=1e-12)
                self.assertAlmostEqual(snap["state"][2], cpp[k]["psi"], delta=1e-12)

    def test_deterministic(self):
        other = os.path.join(self.tmp, "again")
        cli.run_all(SCENARIO, PATH, other, self.mesh, only=["plan_view", "turn_rate"])
        for n in ("plan_view.png", "plan_view.svg", "turn_rate.svg"):
            with open(os.path.join(self.out, n), "rb") as a, open(os.path.join(other, n), "rb") as b:
                self.assertEqual(a.read(), b.read(), n)

    def test_path_coloured_by_local_margin(self):
        from ezlift_figures import common, lifted_view, plan_view
        sc = model.load_scenario(SCENARIO)
        path = model.load_path(PATH)
        pts = np.asarray(path.sample(0.004), dtype=float)
        m = common.local_margin(sc, pts[:, 0], pts[:, 1], pts[:, 2])
        # The planned path is outside every zone: its local margin is >= 1 (up to the checks'
        # tolerance) and the closest approach matches the path file's certified margin.
        with open(PATH) as f:
            stated = json.load(f).get("risk", {}).get("margin")
        self.assertGreaterEqual(float(m.min()), 1.0 - 1e-6)
        if stated is not None:
            self.assertLess(abs(float(m.min()) - stated) / stated, 2e-3)
        for draw in (lambda: plan_view.draw(sc, path, color_by_margin=True),
                     lambda: lifted_view.draw(sc, path, color_by_margin=True)):
            fig = draw()
            lines = [c for c in fig.axes[0].collections if c.get_gid() == "trajectory"]
            self.assertEqual(len(lines), 1)
            arr = lines[0].get_array()
            self.assertGreaterEqual(float(arr.min()), common.MARGIN_RANGE[0])
            self.assertLessEqual(float(arr.max()), common.MARGIN_RANGE[1])
            style.plt.close(fig)

    def test_lifted_view_analytic_and_free_goal(self):
        from ezlift_figures import lifted_view, plan_view
        sc = model.load_scenario(os.path.join(DATA, "example_free_goal_heading.json"))
        fig = lifted_view.draw(sc, None)
        gids = [c.get_gid() for c in fig.axes[0].collections]
        self.assertEqual(sum(1 for g in gids if g and re.fullmatch(r"ez_\d+", g)), len(sc.zones))
        goal = [l for l in fig.axes[0].get_lines() if l.get_gid() == "goal"]
        self.assertEqual(len(goal), 1)  # the vertical line of a free terminal heading
        style.plt.close(fig)
        fig = plan_view.draw(sc, None)  # no path (no solution): the scenario alone
        self.assertFalse(any(l.get_gid() == "trajectory" for l in fig.axes[0].get_lines()))
        starts = [p.get_gid() for p in fig.axes[0].patches if (p.get_gid() or "").endswith("_start")]
        self.assertEqual(len(starts), len(sc.zones))
        style.plt.close(fig)


class MonteCarloTest(unittest.TestCase):
    def test_summary_by_hand(self):
        trials = montecarlo.load_trials(TRIALS)  # the truncated last line is skipped
        self.assertEqual(len(trials), 7)
        s = montecarlo.summarize(trials)
        a4 = s[("rrtstar", "analytic", 4)]
        self.assertEqual(a4["budgets"], [0.1, 1.0, 5.0])
        self.assertEqual(a4["feasible"], 3)  # the infeasible trial is left out
        self.assertAlmostEqual(a4["success"][0], 200 / 3)
        self.assertEqual(a4["success"][1:], [100.0, 100.0])
        for got, want in zip(a4["mean_length"], [1.55, 1.5, (1.44 + 1.46 + 1.5) / 3]):
            self.assertAlmostEqual(got, want, delta=1e-12)
        a8 = s[("rrtstar", "analytic", 8)]
        self.assertEqual(a8["success"], [0.0, 50.0, 100.0])
        self.assertTrue(math.isnan(a8["mean_length"][0]))
        self.assertAlmostEqual(a8["mean_length"][1], 1.7)
        self.assertAlmostEqual(a8["mean_length"][2], 1.65)
        self.assertEqual(s[("rrtstar", "mesh", 4)]["success"], [100.0, 100.0, 100.0])
        # A thread count K != 1 is its own configuration, "PLANNER:tK"; a bad count is refused.
        t2 = dict(trials[0], threads=2)
        s2 = montecarlo.summarize(trials + [t2])
        self.assertEqual(s2[("rrtstar:t2", trials[0]["checker"], trials[0]["zones"])]["trials"], 1)
        self.assertEqual(s2[("rrtstar", "analytic", 4)], a4)
        tmp = tempfile.mkdtemp(prefix="ezlift-mctest-")
        try:
            for bad in (1, 0, "2", True):
                path = os.path.join(tmp, "trials.jsonl")
                with open(path, "w") as f:
                    f.write(json.dumps(dict(trials[0], threads=bad)) + "\n")
                with self.assertRaises(errors.FigureInputError):
                    montecarlo.load_trials(path)
        finally:
            shutil.rmtree(tmp)

    def test_plot(self):
        tmp = tempfile.mkdtemp(prefix="ezlift-mctest-")
        try:
            cli.run_montecarlo(TRIALS, tmp)
            self.assertEqual(sorted(os.listdir(tmp)), ["montecarlo.png", "montecarlo.svg"])
            png_size(os.path.join(tmp, "montecarlo.png"))
            ids = svg_ids(os.path.join(tmp, "montecarlo.svg"))
            for key in ("success_N4_rrtstar_analytic", "success_N8_rrtstar_analytic", "success_N4_rrtstar_mesh",
                        "length_N4_rrtstar_analytic", "paper_5s"):
                self.assertTrue(has_path(ids[key]), key)
            self.assertNotIn("paper_120s", ids)  # 120 s lies outside the budgets of the fixture
            text = read_text(os.path.join(tmp, "montecarlo.svg"))
            self.assertIn("85.4–99 %", text)
            self.assertIn("[LU]", text)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_iteration_budgets_have_no_paper_ranges(self):
        tmp = tempfile.mkdtemp(prefix="ezlift-mctest-")
        try:
            lines = read_text(os.path.join(TRIALS, "trials.jsonl")).splitlines()[:7]
            lines = [l.replace('"rrtstar"', '"rrtstar+discrete"') for l in lines]
            write_text(os.path.join(tmp, "trials.jsonl"), "\n".join(lines) + "\n")
            write_text(os.path.join(tmp, "protocol.json"), json.dumps({"protocol": {"budget_unit": "iterations"}}))
            out = os.path.join(tmp, "out")
            cli.run_montecarlo(tmp, out)
            ids = svg_ids(os.path.join(out, "montecarlo.svg"))
            self.assertIn("success_N4_rrtstar_discrete_analytic", ids)
            self.assertNotIn("paper_5s", ids)
            self.assertIn("planner iterations", read_text(os.path.join(out, "montecarlo.svg")))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_corrupt_middle_line_is_an_error(self):
        tmp = tempfile.mkdtemp(prefix="ezlift-mctest-")
        try:
            lines = read_text(os.path.join(TRIALS, "trials.jsonl")).splitlines()
            lines.insert(2, '{"zones": 4, "broken')
            write_text(os.path.join(tmp, "trials.jsonl"), "\n".join(lines) + "\n")
            with self.assertRaises(errors.FigureInputError) as e:
                montecarlo.load_trials(tmp)
            self.assertIn("line 3", str(e.exception))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class ScriptTest(unittest.TestCase):
    """The command line of the script: exit codes, one-line errors, nothing half-written."""

    def run_script(self, *args, env=None):
        e = dict(os.environ)
        if env:
            e.update(env)
        return subprocess.run([sys.executable, "-B", SCRIPT] + list(args), capture_output=True, text=True, env=e)

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="ezlift-figcli-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assert_one_line_error(self, res, code, text):
        self.assertEqual(res.returncode, code, res.stderr)
        self.assertEqual(len(res.stderr.strip().splitlines()), 1, res.stderr)
        self.assertIn(text, res.stderr)
        self.assertNotIn("Traceback", res.stderr)

    def test_bad_inputs(self):
        out = os.path.join(self.tmp, "out")
        bad_json = os.path.join(self.tmp, "bad.json")
        write_text(bad_json, "{not json")
        no_solution = os.path.join(self.tmp, "none.json")
        d = json.loads(read_text(PATH))
        d["status"] = "no_solution"
        write_text(no_solution, json.dumps(d))
        bad_turn = os.path.join(self.tmp, "turn.json")
        d = json.loads(read_text(PATH))
        d["segments"][1]["turn"] = "X"
        write_text(bad_turn, json.dumps(d))
        cases = [
            (("all", "--scenario", SCENARIO, "--path", os.path.join(self.tmp, "missing.json"), "--out", out), "missing.json"),
            (("all", "--scenario", bad_json, "--path", PATH, "--out", out), "bad.json: (json)"),
            (("all", "--scenario", SCENARIO, "--path", no_solution, "--out", out), "holds no path"),
            (("all", "--scenario", SCENARIO, "--path", bad_turn, "--out", out), "segments[1].turn"),
            (("all", "--scenario", SCENARIO, "--path", PATH, "--out", out, "--mesh", bad_json), "bad.json"),
            (("all", "--scenario", SCENARIO, "--path", PATH, "--out", out, "--only", "nosuch"), "--only"),
            (("all", "--scenario", os.path.join(DATA, "bad", "r_min_above_r_max.json"), "--path", PATH, "--out", out), "r_min"),
            (("plan", "--scenario", SCENARIO, "--output", os.path.join(self.tmp, "p.jpg")), "--figure"),
            (("montecarlo", "--trials", self.tmp, "--out", out), "trials.jsonl"),
            (("all", "--bogus"), "usage"),
        ]
        for args, text in cases:
            with self.subTest(args=args):
                self.assert_one_line_error(self.run_script(*args), errors.EXIT_BAD_INPUT, text)
        self.assertFalse(os.path.exists(out))

    def test_unwritable_out_dir_writes_nothing(self):
        blocker = os.path.join(self.tmp, "file")
        write_text(blocker, "x")
        res = self.run_script("all", "--scenario", SCENARIO, "--path", PATH, "--out", os.path.join(blocker, "sub"))
        self.assert_one_line_error(res, errors.EXIT_BAD_INPUT, "--out")
        res = self.run_script("all", "--scenario", SCENARIO, "--path", PATH, "--out", blocker)
        self.assert_one_line_error(res, errors.EXIT_BAD_INPUT, "not a directory")
        self.assertEqual(os.listdir(self.tmp), ["file"])

    def test_failure_keeps_previous_outputs_and_leaves_no_temporaries(self):
        out = os.path.join(self.tmp, "out")
        os.mkdir(out)
        write_text(os.path.join(out, "plan_view.png"), "old")
        with self.assertRaises(RuntimeError):
            with style.AtomicOutputs() as outputs:
                fig = style.plt.figure()
                outputs.save_figure(fig, os.path.join(out, "plan_view"))
                raise RuntimeError("failure after the first figure")
        self.assertEqual(os.listdir(out), ["plan_view.png"])
        self.assertEqual(read_text(os.path.join(out, "plan_view.png")), "old")

    def test_plan_subcommand_writes_png_and_svg(self):
        res = self.run_script("--list", "plan", "--scenario", SCENARIO, "--path", PATH, "--output", os.path.join(self.tmp, "plan.svg"))
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)), ["plan.png", "plan.svg"])
        self.assertEqual(len(res.stdout.split()), 2)

    def test_missing_matplotlib(self):
        fake = os.path.join(self.tmp, "fake")
        os.makedirs(os.path.join(fake, "matplotlib"))
        write_text(os.path.join(fake, "matplotlib", "__init__.py"), "raise ImportError('No module named matplotlib')\n")
        out = os.path.join(self.tmp, "out")
        res = self.run_script("all", "--scenario", SCENARIO, "--path", PATH, "--out", out, env={"PYTHONPATH": fake})
        self.assert_one_line_error(res, errors.EXIT_MISSING_DEPENDENCY, "python3-matplotlib")
        self.assertFalse(os.path.exists(out))


class ZoneModelsTest(unittest.TestCase):
    """The figures' re-implementation of the three range models (model.Zone.threat_range)."""

    def setUp(self):
        self.scenario = model.load_scenario(os.path.join(DATA, "example_mixed_models.json"))

    def test_models_read(self):
        kinds = [z.model for z in self.scenario.zones]
        self.assertEqual(sorted(set(kinds)), ["bez", "cardioid", "table"])

    def test_bez_formula_and_disc_picture(self):
        z = next(q for q in self.scenario.zones if q.model == "bez")
        big_r, mu, r = z.pursuer_range, z.speed_ratio, z.capture_radius
        self.assertAlmostEqual(z.r_max, big_r * (1 + mu) + r, delta=1e-15)
        for k in range(73):
            a = -math.pi + 2 * math.pi * k / 72
            rho = float(z.threat_range(a))
            want = -mu * big_r * math.cos(a) + math.sqrt((big_r + r) ** 2 - (mu * big_r * math.sin(a)) ** 2)
            self.assertAlmostEqual(rho, want, delta=1e-15)
            # the point at distance rho along lambda = 0 with heading a lies on the disc's rim
            self.assertAlmostEqual(math.hypot(rho + mu * big_r * math.cos(a), mu * big_r * math.sin(a)), big_r + r, delta=1e-14)

    def test_table_interpolates_and_mirrors(self):
        z = next(q for q in self.scenario.zones if q.model == "table")
        k = len(z.ranges)
        for i, v in enumerate(z.ranges):
            self.assertAlmostEqual(float(z.threat_range(math.pi * i / (k - 1))), v, delta=1e-15)
            self.assertAlmostEqual(float(z.threat_range(-math.pi * i / (k - 1))), v, delta=1e-15)
        h = math.pi / (k - 1)
        self.assertAlmostEqual(float(z.threat_range(0.5 * h)), 0.5 * (z.ranges[0] + z.ranges[1]), delta=1e-15)
        self.assertAlmostEqual(float(z.threat_range(0.5 * h + 2 * math.pi)), 0.5 * (z.ranges[0] + z.ranges[1]), delta=1e-14)

    def test_slices_and_snapshots_use_each_zone_shape(self):
        for z in self.scenario.zones:
            for psi in (0.0, 1.0, 4.0):
                sl = model.heading_slice_curve(z, psi, n=181)
                for p in sl[::20]:
                    th = math.atan2(p[1] - z.cy, p[0] - z.cx)
                    self.assertAlmostEqual(math.hypot(p[0] - z.cx, p[1] - z.cy), float(z.threat_range(psi - th)), delta=1e-12)
                if z.model != "cardioid":
                    dyn = model.dynamic_ez_curve(z, 0.1, 0.2, psi, n=181)
                    self.assertTrue((dyn == sl).all())

    def test_bad_model_keys(self):
        tmp = tempfile.mkdtemp()
        try:
            base = json.loads(read_text(os.path.join(DATA, "example_mixed_models.json")))
            for zone, field in (({"center": [0.5, 0.5], "model": "bez", "pursuer_range": 0.1, "speed_ratio": 1.0}, "zones[0].speed_ratio"),
                                ({"center": [0.5, 0.5], "model": "table", "ranges": [0.0, 0.0]}, "zones[0].ranges"),
                                ({"center": [0.5, 0.5], "model": "disc"}, "zones[0].model")):
                base["zones"] = [zone]
                f = os.path.join(tmp, "s.json")
                write_text(f, json.dumps(base))
                with self.assertRaises(errors.FigureInputError) as cm:
                    model.load_scenario(f)
                self.assertIn(field, str(cm.exception))
        finally:
            shutil.rmtree(tmp)


if __name__ == "__main__":
    unittest.main(verbosity=1)
