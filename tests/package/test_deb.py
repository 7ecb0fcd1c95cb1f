#!/usr/bin/env python3
"""The Debian packages: `cpack -G DEB` in the build folder makes linework, linework-oiio, linework-gl.

usage: test_deb.py BUILD_DIR LINEWORK_BINARY

linework depends on runtime libraries only (no -dev package) and on no GL, EGL, GLFW or X11
library; its executable does not link them either (readelf NEEDED), so it runs on a headless
node. linework-gl carries the OpenGL path and its libraries.
"""
import pathlib
import re
import subprocess
import sys
import tempfile
import unittest

BUILD, LINEWORK = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
GL_LIBRARIES = re.compile(r"glfw|x11|xcb|xrandr|xinerama|xcursor|libegl|libgl1|libgl\b|opengl|epoxy|glx|wayland", re.I)


def run(*command, cwd=None):
    return subprocess.run(command, capture_output=True, text=True, check=True, cwd=cwd).stdout


def depends(deb):
    field = run("dpkg-deb", "--field", str(deb), "Depends")
    return [d.strip() for d in field.replace("\n", " ").split(",") if d.strip()]


class DebPackages(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.TemporaryDirectory(prefix="linework-deb-")
        out = pathlib.Path(cls.folder.name)
        run("cpack", "-G", "DEB", "-B", str(out), cwd=BUILD)
        cls.debs = {p.name.split("_")[0]: p for p in out.glob("*.deb")}

    @classmethod
    def tearDownClass(cls):
        cls.folder.cleanup()

    def test_linework_depends_on_runtime_libraries_only(self):
        self.assertIn("linework", self.debs, self.debs)
        deps = depends(self.debs["linework"])
        self.assertTrue(deps)
        names = [re.split(r"[ (|]", d)[0] for d in deps]
        for name in names:
            self.assertFalse(name.endswith("-dev"), f"a development package: {name}")
            self.assertIsNone(GL_LIBRARIES.search(name), f"a GL/X11 library: {name}")
        for runtime in ("libcairo2", "libtbb12", "libassimp5", "libembree3-3"):
            self.assertTrue(any(n == runtime for n in names), f"{runtime} in {names}")
        self.assertFalse(any(n.startswith("libopenimageio") for n in names), "OpenImageIO is linework-oiio's")

    def test_linework_holds_the_command_and_its_files(self):
        files = run("dpkg-deb", "--contents", str(self.debs["linework"]))
        for path in ("./usr/bin/linework", "./usr/share/bash-completion/completions/linework"):
            self.assertRegex(files, rf"{re.escape(path)}\n", path)
        self.assertRegex(files, r"\./usr/share/man/man1/linework-render\.1")
        self.assertNotIn("linework-gl", files)
        self.assertNotIn("/include/", files)

    def test_linework_oiio_carries_the_plugin(self):
        self.assertIn("./usr/lib/linework/liblw_oiio.so", run("dpkg-deb", "--contents", str(self.debs["linework-oiio"])))
        deps = depends(self.debs["linework-oiio"])
        self.assertTrue(any(d.startswith("libopenimageio") for d in deps), deps)
        self.assertIn("linework-oiio", run("dpkg-deb", "--field", str(self.debs["linework"]), "Recommends"))

    def test_linework_gl_carries_the_gl_libraries(self):
        self.assertIn("linework-gl", self.debs, self.debs)
        self.assertIn("./usr/bin/linework-gl", run("dpkg-deb", "--contents", str(self.debs["linework-gl"])))
        deps = depends(self.debs["linework-gl"])
        self.assertTrue(any(d.startswith("libglfw3") for d in deps), deps)
        self.assertTrue(any(re.match(r"linework \(= [0-9.]+\)", d) for d in deps), deps)

    def test_the_command_links_no_gl_or_x11(self):
        needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", run("readelf", "-d", str(LINEWORK)))
        self.assertIn("libembree3.so.3", needed)
        self.assertEqual([n for n in needed if GL_LIBRARIES.search(n)], [], needed)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
