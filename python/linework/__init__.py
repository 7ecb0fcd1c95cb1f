"""Linework from Python: exact line drawings of triangle meshes.

    import linework
    drawing = linework.render("bunny.obj", size=(800, 600), style="none", hidden=True)
    for stroke in drawing.strokes:
        stroke.type, stroke.visible, stroke.qi, stroke.points  # points: N x 2, image pixels
    drawing.save("bunny.svg")

render(mesh, **options): mesh is a file path or a (vertices, faces) pair of arrays (N x 3
floats, M x 3 vertex indices). The options are those of `linework render` (see
`linework render --help`), with underscores for dashes: size=(w, h), eye=(x, y, z), target, up,
fov, azimuth, elevation, view, ortho, lines="contour,crease" (or a list), style, hidden=True,
qi_max, crease_angle, join, samples, page, dpi, plotter=True, ... An unknown option raises
TypeError; a bad value or a bad file raises ValueError with the command's message.
"""
from ._linework import Drawing, Stroke, render, render_options, __version__

__all__ = ["Drawing", "Stroke", "render", "render_options", "__version__"]
