"""The Python module against known answers: run by CTest with PYTHONPATH=build/python."""
import math
import os
import pathlib
import re
import tempfile
import unittest

import numpy as np

import linework


def icosphere(level):
    """Unit icosphere: the icosahedron, each triangle split in four `level` times, on the sphere."""
    t = (1.0 + 5.0 ** 0.5) / 2.0
    vertices = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
                (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    vertices = [np.array(v, float) / np.linalg.norm(v) for v in vertices]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(level):
        midpoints = {}

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in midpoints:
                m = vertices[a] + vertices[b]
                vertices.append(m / np.linalg.norm(m))
                midpoints[key] = len(vertices) - 1
            return midpoints[key]

        split = []
        for a, b, c in faces:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            split += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = split
    return np.array(vertices, np.float64), np.array(faces, np.int64)


CUBE_OBJ = """v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1
f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 4 8 7\nf 4 7 3\nf 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6
"""


def length(points, closed):
    steps = np.diff(np.vstack([points, points[:1]]) if closed else points, axis=0)
    return float(np.sum(np.hypot(steps[:, 0], steps[:, 1])))


class SphereFromArrays(unittest.TestCase):
    def test_one_closed_visible_contour_of_the_analytic_radius(self):
        vertices, faces = icosphere(4)
        d, fov, size = 4.0, 36.0, 800
        drawing = linework.render((vertices, faces), size=(size, size), eye=(0, 0, d), target=(0, 0, 0),
                                  fov=fov, style="none")
        self.assertIsNone(drawing.image)
        contours = [s for s in drawing.strokes if s.type == "contour"]
        self.assertEqual(len(contours), 1)
        contour = contours[0]
        self.assertTrue(contour.visible)
        self.assertEqual(contour.qi, 0)
        self.assertTrue(contour.closed)
        self.assertEqual(contour.points.shape[1], 2)
        self.assertEqual(contour.points.dtype, np.float64)
        # The outline of a unit sphere seen from distance d: angular radius asin(1/d).
        radius_px = math.tan(math.asin(1.0 / d)) / math.tan(math.radians(fov / 2)) * size / 2
        distances = np.hypot(contour.points[:, 0] - size / 2, contour.points[:, 1] - size / 2)
        self.assertLess(np.max(np.abs(distances / radius_px - 1.0)), 0.01)
        self.assertAlmostEqual(length(contour.points, True) / (2 * math.pi * radius_px), 1.0, delta=0.01)
        # Nothing but the contour on a smooth convex sphere.
        self.assertEqual(len(drawing.strokes), 1)

    def test_hidden_lines_come_with_hidden_true(self):
        vertices, faces = icosphere(2)
        drawing = linework.render((vertices, faces), size=(200, 200), style="none", lines="all", crease_angle=5,
                                  hidden=True)
        self.assertTrue(any(not s.visible and s.qi > 0 for s in drawing.strokes))
        self.assertTrue(all(s.visible == (s.qi == 0) for s in drawing.strokes))

    def test_image_shape_matches_size(self):
        vertices, faces = icosphere(2)
        drawing = linework.render((vertices, faces), size=(64, 48), style="toon", samples=1)
        self.assertEqual(drawing.image.shape, (48, 64, 4))
        self.assertEqual(drawing.image.dtype, np.float32)
        # White paper in the corner, the black contour and toon bands inside.
        np.testing.assert_allclose(drawing.image[0, 0], [1, 1, 1, 1], atol=1e-6)
        self.assertLess(float(drawing.image[:, :, :3].min()), 0.2)


class CubeFromFile(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.TemporaryDirectory()
        self.cube = pathlib.Path(self.folder.name) / "cube.obj"
        self.cube.write_text(CUBE_OBJ)

    def tearDown(self):
        self.folder.cleanup()

    def test_visible_edges_of_a_cube_in_orthographic_view(self):
        # Seen along d from far away (orthographic), an edge of length 2 along axis i projects to
        # 2 sqrt(1 - d_i^2); the silhouette has 2 edges per axis, the 9 visible creases 3 per axis.
        d = np.array([3.0, 2.0, 4.0]) / math.sqrt(29.0)
        per_axis = 2.0 * float(np.sum(np.sqrt(1.0 - d * d))) * 100.0  # 100 px a unit: 400 px for 4
        for mesh in (str(self.cube), self.cube):  # a str and a path-like
            # join=0: exact chains, every visible edge whole (tidying trims ends along other strands).
            drawing = linework.render(mesh, size=(400, 400), eye=(3, 2, 4), target=(0, 0, 0), ortho=4, style="none",
                                      lines=["contour", "crease"], join=0)
            visible = {}
            for s in drawing.strokes:
                self.assertTrue(s.visible)
                visible[s.type] = visible.get(s.type, 0.0) + length(s.points, s.closed)
            self.assertAlmostEqual(visible["contour"] / (2 * per_axis), 1.0, delta=1e-6)
            self.assertAlmostEqual(visible["ridge"] / (3 * per_axis), 1.0, delta=1e-6)
            self.assertEqual(set(visible), {"contour", "ridge"})

    def test_svg_text_and_saved_files(self):
        drawing = linework.render(self.cube, size=(300, 200), style="gooch", samples=1)
        svg = drawing.to_svg()
        self.assertTrue(svg.lstrip().startswith("<?xml") or svg.lstrip().startswith("<svg"))
        self.assertEqual(svg.count("<path"), len(drawing.strokes))
        out = pathlib.Path(self.folder.name) / "cube.svg"
        drawing.save(out)
        # The same document, but for the ids, which start with the file's name.
        def without_id_prefix(text):
            return re.sub(r' id="[^"]*?(layer[0-9]+-|namedview)', r' id="\1', text)
        self.assertEqual(without_id_prefix(out.read_text()), without_id_prefix(svg))
        self.assertIn('id="cube-layer1-', out.read_text())
        png = pathlib.Path(self.folder.name) / "cube.png"
        drawing.save(str(png))
        self.assertEqual(png.read_bytes()[:8], b"\x89PNG\r\n\x1a\n")


    def test_line_sets_pass_through_as_on_the_command_line(self):
        # Seen as above: the silhouette's 4 px a unit per axis in one set, the visible creases in
        # another; a list gives the option once per set, drawn in that order, a layer each.
        drawing = linework.render(self.cube, size=(400, 400), eye=(3, 2, 4), target=(0, 0, 0), ortho=4,
                                  style="none", join=0, lines="contour,crease",
                                  line_set=["name=creases;types=crease;color=#0000ff", "name=outline;types=contour"])
        svg = drawing.to_svg()
        self.assertEqual(re.findall(r'inkscape:label="([^"]*)"', svg), ["creases", "outline"])
        self.assertEqual([s.type for s in drawing.strokes][-1], "contour")
        self.assertIn('stroke="#0000ff"', svg)
        with self.assertRaisesRegex(ValueError, "no object named 'lid'"):
            linework.render(self.cube, style="none", line_set="objects=lid")


class Errors(unittest.TestCase):
    def test_unreadable_file_raises_value_error_naming_it(self):
        with tempfile.TemporaryDirectory() as folder:
            bad = os.path.join(folder, "broken.obj")
            with open(bad, "w") as f:
                f.write("v 0 0 0\nf 1 2 3\n")
            with self.assertRaises(ValueError) as caught:
                linework.render(bad, style="none")
            self.assertIn("broken.obj", str(caught.exception))
            missing = os.path.join(folder, "missing.obj")
            with self.assertRaises(ValueError) as caught:
                linework.render(missing)
            self.assertIn("missing.obj", str(caught.exception))

    def test_bad_arrays_raise_value_error(self):
        vertices, faces = icosphere(0)
        with self.assertRaisesRegex(ValueError, "out of range"):
            linework.render((vertices, faces + 100))
        with self.assertRaisesRegex(ValueError, "N x 3"):
            linework.render((vertices[:, :2], faces))
        nan = vertices.copy()
        nan[3, 1] = float("nan")
        with self.assertRaises(ValueError):
            linework.render((nan, faces))

    def test_bad_value_raises_the_commands_message(self):
        vertices, faces = icosphere(0)
        with self.assertRaisesRegex(ValueError, "--size 12by5: expected WIDTHxHEIGHT"):
            linework.render((vertices, faces), size="12by5")
        with self.assertRaisesRegex(ValueError, "--fov"):
            linework.render((vertices, faces), fov=float("nan"))

    def test_unknown_option_raises_type_error_naming_it(self):
        vertices, faces = icosphere(0)
        with self.assertRaisesRegex(TypeError, "'stlye'"):
            linework.render((vertices, faces), stlye="gooch")
        with self.assertRaisesRegex(TypeError, "'output'"):
            linework.render((vertices, faces), output="x.png")  # Drawing.save's job
        with self.assertRaises(TypeError):
            linework.render((vertices, faces), hidden="yes")
        self.assertIn("crease_angle", linework.render_options())


if __name__ == "__main__":
    unittest.main()
