"""The installed package: `cmake --install` into a temporary prefix, then examples/consumer
configured and built against it with find_package(linework), run on a cube, and its SVG checked
against the cube's known visible edges. Also `import linework` from that prefix, when the build
has the Python module.

    test_consumer.py BUILD_DIR SOURCE_DIR
"""
import math
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

CUBE_OBJ = """v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1
f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 4 8 7\nf 4 7 3\nf 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6
"""
SVG = "{http://www.w3.org/2000/svg}"
INKSCAPE_LABEL = "{http://www.inkscape.org/namespaces/inkscape}label"


def run(command, **kwargs):
    result = subprocess.run(command, capture_output=True, text=True, **kwargs)
    if result.returncode != 0:
        sys.exit(f"FAILED ({result.returncode}): {' '.join(map(str, command))}\n{result.stdout}\n{result.stderr}")
    return result.stdout


def path_length(d):
    """Length of a polyline path as the layered writer emits it: M x,y Lx,y x,y ... [Z]."""
    if not re.fullmatch(r"M[-0-9., ]+(L[-0-9., ]+)?Z?", d.strip()):
        sys.exit(f"not a polyline path: {d[:80]}")
    numbers = [float(n) for n in re.findall(r"-?[0-9.]+", d)]
    points = list(zip(numbers[0::2], numbers[1::2]))
    if d.strip().endswith("Z"):
        points.append(points[0])
    return sum(math.dist(a, b) for a, b in zip(points, points[1:]))


def main():
    build, source = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    failures = []
    with tempfile.TemporaryDirectory(prefix="linework-package-") as folder:
        folder = pathlib.Path(folder)
        prefix = folder / "prefix"
        run(["cmake", "--install", str(build), "--prefix", str(prefix)])
        config = list(prefix.glob("lib*/**/cmake/linework/lineworkConfig.cmake"))
        if not config:
            sys.exit("no lineworkConfig.cmake under " + str(prefix))
        if not (prefix / "include/linework/apps/pipeline.h").is_file():
            sys.exit("include/linework/apps/pipeline.h was not installed")

        env = dict(os.environ, CCACHE_BASEDIR=str(folder), CCACHE_NOHASHDIR="true")
        configure = ["cmake", "-S", str(source / "examples/consumer"), "-B", str(folder / "build"), "-G", "Ninja",
                     "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_PREFIX_PATH=" + str(prefix)]
        if shutil.which("ccache"):
            configure.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
        run(configure, env=env)
        run(["cmake", "--build", str(folder / "build")], env=env)

        cube = folder / "cube.obj"
        cube.write_text(CUBE_OBJ)
        svg = folder / "cube.svg"
        print(run([str(folder / "build/consumer"), str(cube), str(svg)]), end="")

        # The consumer's view: orthographic along d = (3, 2, 4)/sqrt(29), 1.25 diagonals (2 sqrt 3)
        # over 400 px. An edge of length 2 along axis i projects to 2 sqrt(1 - d_i^2); the
        # silhouette has 2 edges per axis, the 9 visible creases (ridges) 3 per axis.
        d = [c / math.sqrt(29.0) for c in (3.0, 2.0, 4.0)]
        px_per_unit = 400.0 / (1.25 * 2.0 * math.sqrt(3.0))
        per_axis = sum(2.0 * math.sqrt(1.0 - c * c) for c in d) * px_per_unit
        expected = {"contour visible": 2 * per_axis, "ridge visible": 3 * per_axis}

        layers = {}
        for group in ET.parse(svg).getroot().iter(SVG + "g"):
            label = group.get(INKSCAPE_LABEL)
            if label:
                layers[label] = [p.get("d") for p in group.iter(SVG + "path")]
        if set(layers) != set(expected):
            failures.append(f"layers {sorted(layers)}, expected {sorted(expected)}")
        if len(layers.get("contour visible", [])) != 1:
            failures.append(f"{len(layers.get('contour visible', []))} contour paths, expected 1 (the closed silhouette)")
        for label, length in expected.items():
            got = sum(path_length(d) for d in layers.get(label, []))
            print(f"{label}: {len(layers.get(label, []))} paths, {got:.2f} px (expected {length:.2f} px)")
            if abs(got / length - 1.0) > 1e-3:  # the SVG rounds to 0.01 px
                failures.append(f"{label}: {got:.2f} px, expected {length:.2f} px")

        python_dirs = list(prefix.glob("lib/python3*/dist-packages"))
        if python_dirs:
            version = run([sys.executable, "-c", "import linework; print(linework.__version__)"],
                          env=dict(os.environ, PYTHONPATH=str(python_dirs[0])), cwd=folder)
            print("installed Python module: linework", version.strip())
    if failures:
        sys.exit("\n".join(failures))


if __name__ == "__main__":
    main()
