#!/usr/bin/env python3
"""The Blender add-on (blender/linework_addon.py).

usage: test_addon.py SOURCE_DIR LINEWORK_BINARY [BLENDER]

Without Blender: its camera conversion gives Blender's field of view for every sensor fit, the
Y-up pose the glTF exporter uses, and the same drawing as Linework's own --focal-length. With
Blender (Debian's `blender`, headless): the add-on draws the factory scene's cube from its camera,
loads the PNG and the SVG back, and the drawing's extent is where Blender itself projects the
cube's corners, within 0.05 px (the SVG rounds to 0.01 px; measured: 0.005).
"""
import importlib.util
import json
import math
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import unittest

SOURCE, LINEWORK = pathlib.Path(sys.argv[1]), sys.argv[2]
BLENDER = sys.argv[3] if len(sys.argv) > 3 else None

spec = importlib.util.spec_from_file_location("linework_addon", SOURCE / "blender" / "linework_addon.py")
addon = importlib.util.module_from_spec(spec)
spec.loader.exec_module(addon)


def svg_points(text):
    """Every coordinate pair of the SVG's paths (polylines: M/L and numbers), in image pixels."""
    points = []
    for d in re.findall(r' d="([^"]*)"', text):
        numbers = [float(n) for n in re.findall(r"-?[0-9]+(?:\.[0-9]+)?", d)]
        points += list(zip(numbers[0::2], numbers[1::2]))
    return points


def rotation_x(degrees):
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return [[1, 0, 0], [0, c, -s], [0, s, c]]


def matrix(rotation, location):
    return [rotation[0] + [location[0]], rotation[1] + [location[1]], rotation[2] + [location[2]], [0, 0, 0, 1]]


class CameraConversion(unittest.TestCase):
    def test_field_of_view_follows_the_sensor_fit(self):
        # 50 mm on a 36 mm sensor: 2 atan(18/50) = 39.598 deg across the larger side.
        across = math.degrees(2 * math.atan(18 / 50))
        self.assertAlmostEqual(addon.vertical_fov_degrees(50, 36, 24, "AUTO", 1080, 1920), across, 9)
        self.assertAlmostEqual(addon.vertical_fov_degrees(50, 36, 24, "AUTO", 1920, 1080),
                               math.degrees(2 * math.atan(18 / 50 * 1080 / 1920)), 9)
        self.assertAlmostEqual(addon.vertical_fov_degrees(50, 36, 24, "AUTO", 1920, 1080), 22.8952, 4)
        self.assertAlmostEqual(addon.vertical_fov_degrees(50, 36, 24, "VERTICAL", 1920, 1080),
                               math.degrees(2 * math.atan(12 / 50)), 9)
        self.assertAlmostEqual(addon.vertical_fov_degrees(50, 36, 24, "HORIZONTAL", 1080, 1920),
                               math.degrees(2 * math.atan(18 / 50 * 1920 / 1080)), 9)
        self.assertAlmostEqual(addon.ortho_height(6.0, "AUTO", 400, 300), 4.5)
        self.assertAlmostEqual(addon.ortho_height(6.0, "AUTO", 300, 400), 6.0)

    def test_pose_is_turned_to_y_up(self):
        # Blender's front camera: at -10 on Y, turned 90 deg about X, looking along +Y, Z up.
        args = addon.camera_arguments(matrix(rotation_x(90), [0, -10, 0]), "PERSP", 50, 36, 24, "AUTO", 6, 400, 300)
        values = dict(zip(args[0::2], args[1::2]))
        floats = lambda text: [float(v) for v in text.split(",")]
        for got, expected in zip(floats(values["--eye"]), [0, 0, 10]):
            self.assertAlmostEqual(got, expected, 9)
        for got, expected in zip(floats(values["--target"]), [0, 0, 9]):
            self.assertAlmostEqual(got, expected, 9)
        for got, expected in zip(floats(values["--up"]), [0, 1, 0]):
            self.assertAlmostEqual(got, expected, 9)
        self.assertAlmostEqual(float(values["--fov"]), math.degrees(2 * math.atan(18 / 50 * 300 / 400)), 6)
        ortho = addon.camera_arguments(matrix(rotation_x(90), [0, -10, 0]), "ORTHO", 50, 36, 24, "AUTO", 6, 400, 300)
        self.assertEqual(ortho[-2:], ["--ortho", "4.5"])

    def test_the_same_drawing_as_lineworks_focal_length(self):
        with tempfile.TemporaryDirectory() as folder:
            mesh = os.path.join(folder, "quad.obj")
            with open(mesh, "w") as f:
                f.write("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nv 0 0 -1\nf 1 2 3 4\nf 1 5 2\n")
            camera = addon.camera_arguments(matrix(rotation_x(90), [0.3, -6, 0.2]), "PERSP", 35, 36, 24, "AUTO", 6,
                                            320, 200)
            by_addon = addon.linework_command(LINEWORK, mesh, camera, 320, 200, "none", "", False,
                                              os.path.join(folder, "a.svg"))
            subprocess.run(by_addon, check=True)
            lens = camera[:6] + ["--focal-length", "35"]
            subprocess.run(addon.linework_command(LINEWORK, mesh, lens, 320, 200, "none", "", False,
                                                  os.path.join(folder, "b.svg")), check=True)
            a, b = (svg_points(pathlib.Path(folder, n).read_text()) for n in ("a.svg", "b.svg"))
            self.assertTrue(a)
            self.assertEqual(len(a), len(b))
            for p, q in zip(a, b):
                self.assertAlmostEqual(p[0], q[0], delta=0.011)
                self.assertAlmostEqual(p[1], q[1], delta=0.011)


class InBlender(unittest.TestCase):
    def test_the_addon_draws_what_blenders_camera_sees(self):
        with tempfile.TemporaryDirectory() as folder:
            # Debian's Blender runs the system Python 3.11 and its numpy (the glTF exporter needs it);
            # an interpreter of pyenv or a venv first on PATH would be taken for it.
            env = dict(os.environ, LINEWORK=LINEWORK, PATH="/usr/bin:/bin:" + os.environ.get("PATH", ""))
            run = subprocess.run([BLENDER, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "--python",
                                  str(SOURCE / "tests" / "blender" / "blender_script.py"), "--",
                                  str(SOURCE / "blender" / "linework_addon.py"), folder],
                                 capture_output=True, text=True, env=env, timeout=120)
            self.assertEqual(run.returncode, 0, run.stdout[-3000:] + run.stderr[-3000:])
            result = json.loads(pathlib.Path(folder, "blender.json").read_text())
            self.assertEqual(result["runs"]["PNG"]["status"], ["FINISHED"])
            self.assertEqual(result["runs"]["PNG"]["image_size"], [320, 240])
            self.assertEqual(result["runs"]["SVG"]["status"], ["FINISHED"])
            self.assertTrue(result["runs"]["SVG"]["curves"], "the SVG came back as curves")
            points = svg_points(pathlib.Path(folder, "drawing.svg").read_text())
            corners = result["corners"]
            # The cube's outline spans its projected corners: the drawing's extent is theirs.
            for axis in (0, 1):
                self.assertAlmostEqual(min(p[axis] for p in points), min(c[axis] for c in corners), delta=0.05)
                self.assertAlmostEqual(max(p[axis] for p in points), max(c[axis] for c in corners), delta=0.05)


if BLENDER is None:  # CTest runs this file twice: without Blender, and with it when it is installed
    del InBlender

if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
