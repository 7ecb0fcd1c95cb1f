# Linework for Blender: draws the selected objects with Linework, seen by the scene's active
# camera, and loads the drawing back (PNG as an image, SVG as curves).
#
# Install: Edit > Preferences > Add-ons > Install... this file; set the linework executable in
# the add-on's preferences (default: `linework` on PATH). The button is in Render Properties >
# Linework. What it does: exports the selected objects as glTF (Y-up, modifiers applied), turns
# the active camera into Linework's exact camera options (--eye/--target/--up and --fov or
# --ortho, in glTF's Y-up coordinates, the field of view from the lens, the sensor and its fit as
# Blender computes it), runs `linework render` at the scene's resolution, and loads the result.
#
# The camera conversion (camera_arguments and the functions it uses) needs no Blender: it is
# tested in plain Python (tests/blender/test_addon.py), and against Blender itself when Debian's
# `blender` is installed.
import math
import os
import subprocess
import tempfile

try:
    import bpy
except ImportError:  # plain Python: the conversion functions only
    bpy = None

bl_info = {
    "name": "Linework",
    "author": "Linework",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Properties > Render > Linework",
    "description": "Exact line drawings of the selected objects from the active camera, by Linework",
    "category": "Render",
}


def y_up(v):
    """Blender's Z-up coordinates to glTF's Y-up, as the glTF exporter turns them: (x, y, z) -> (x, z, -y)."""
    return (v[0], v[2], -v[1])


def _normalized(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def vertical_fov_degrees(lens_mm, sensor_width, sensor_height, sensor_fit, width, height):
    """The vertical field of view Blender renders with: the sensor spans the image width
    (HORIZONTAL), its height (VERTICAL), or, with AUTO, its larger side (sensor_width across it)."""
    if sensor_fit == "VERTICAL":
        half = 0.5 * sensor_height / lens_mm
    elif sensor_fit == "HORIZONTAL" or (sensor_fit == "AUTO" and width >= height):
        half = 0.5 * sensor_width / lens_mm * height / width
    else:  # AUTO, portrait: the sensor width spans the height
        half = 0.5 * sensor_width / lens_mm
    return math.degrees(2.0 * math.atan(half))


def ortho_height(ortho_scale, sensor_fit, width, height):
    """The view height of an orthographic camera: ortho_scale spans the sensor's side as the lens does."""
    if sensor_fit == "VERTICAL" or (sensor_fit == "AUTO" and height > width):
        return ortho_scale
    return ortho_scale * height / width


def camera_arguments(matrix_world, camera_type, lens_mm, sensor_width, sensor_height, sensor_fit, ortho_scale,
                     width, height):
    """Linework options for a Blender camera. matrix_world: 4x4 rows (Blender's Matrix, or lists);
    the camera looks down its local -Z with +Y up, in Blender and glTF alike. The scale of the
    matrix is ignored."""
    column = lambda j: tuple(matrix_world[i][j] for i in range(3))
    eye = y_up(column(3))
    forward = y_up(_normalized(tuple(-c for c in column(2))))
    up = y_up(_normalized(column(1)))
    target = tuple(e + f for e, f in zip(eye, forward))
    text = lambda v: ",".join(f"{c:.9g}" for c in v)
    args = ["--eye", text(eye), "--target", text(target), "--up", text(up)]
    if camera_type == "ORTHO":
        args += ["--ortho", f"{ortho_height(ortho_scale, sensor_fit, width, height):.9g}"]
    else:
        args += ["--fov", f"{vertical_fov_degrees(lens_mm, sensor_width, sensor_height, sensor_fit, width, height):.9g}"]
    return args


def render_size(percentage, resolution_x, resolution_y):
    scale = percentage / 100.0
    return max(1, round(resolution_x * scale)), max(1, round(resolution_y * scale))


def linework_command(executable, mesh, camera_args, width, height, style, lines, hidden, output):
    command = [executable, "render", mesh, "--size", f"{width}x{height}", "--style", style, "--quiet"]
    if lines:
        command += ["--lines", lines]
    if hidden:
        command.append("--hidden")
    return command + camera_args + ["-o", output]


if bpy is not None:

    class LineworkPreferences(bpy.types.AddonPreferences):
        bl_idname = __name__
        executable: bpy.props.StringProperty(name="linework executable", default="linework", subtype="FILE_PATH")

    class LineworkSettings(bpy.types.PropertyGroup):
        style: bpy.props.EnumProperty(
            name="Style",
            items=[(s, s.capitalize(), "") for s in ("none", "toon", "gooch", "hatch", "pixel", "flat", "diffuse")],
            default="none")
        lines: bpy.props.StringProperty(name="Lines", default="", description="--lines, e.g. contour,crease (empty: default)")
        hidden: bpy.props.BoolProperty(name="Hidden lines", default=False)
        output: bpy.props.EnumProperty(name="Load as", items=[("SVG", "SVG curves", ""), ("PNG", "PNG image", "")],
                                       default="PNG")
        folder: bpy.props.StringProperty(name="Work folder", default="", subtype="DIR_PATH",
                                         description="Where the glTF and the drawing go (empty: a temporary folder)")

    def _executable(context):
        addon = context.preferences.addons.get(__name__)
        if addon:
            return addon.preferences.executable
        return os.environ.get("LINEWORK", "linework")  # loaded as a script, not as an add-on

    class LINEWORK_OT_render(bpy.types.Operator):
        bl_idname = "linework.render"
        bl_label = "Draw with Linework"
        bl_description = "Draw the selected objects from the active camera with Linework and load the drawing"

        def execute(self, context):
            scene = context.scene
            settings = scene.linework
            camera = scene.camera
            if camera is None or camera.type != "CAMERA":
                self.report({"ERROR"}, "The scene has no active camera")
                return {"CANCELLED"}
            if not context.selected_objects:
                self.report({"ERROR"}, "Select the objects to draw")
                return {"CANCELLED"}
            folder = bpy.path.abspath(settings.folder) if settings.folder else tempfile.mkdtemp(prefix="linework-")
            os.makedirs(folder, exist_ok=True)
            mesh = os.path.join(folder, "selection.glb")
            bpy.ops.export_scene.gltf(filepath=mesh, export_format="GLB", use_selection=True, export_cameras=False,
                                      export_lights=False, export_apply=True, export_yup=True)
            width, height = render_size(scene.render.resolution_percentage, scene.render.resolution_x,
                                        scene.render.resolution_y)
            data = camera.data
            args = camera_arguments(camera.matrix_world, data.type, data.lens, data.sensor_width, data.sensor_height,
                                    data.sensor_fit, data.ortho_scale, width, height)
            output = os.path.join(folder, "drawing." + settings.output.lower())
            command = linework_command(_executable(context), mesh, args, width, height, settings.style,
                                       settings.lines, settings.hidden, output)
            run = subprocess.run(command, capture_output=True, text=True)
            if run.returncode != 0:
                self.report({"ERROR"}, (run.stderr or run.stdout).strip().splitlines()[-1] if (run.stderr or run.stdout)
                            else f"linework failed ({run.returncode})")
                return {"CANCELLED"}
            if settings.output == "PNG":
                image = bpy.data.images.load(output, check_existing=False)
                image.name = "Linework drawing"
            else:
                bpy.ops.import_curve.svg(filepath=output)
            self.report({"INFO"}, f"Linework: {output}")
            return {"FINISHED"}

    class LINEWORK_PT_panel(bpy.types.Panel):
        bl_label = "Linework"
        bl_space_type = "PROPERTIES"
        bl_region_type = "WINDOW"
        bl_context = "render"

        def draw(self, context):
            settings = context.scene.linework
            for name in ("style", "lines", "hidden", "output", "folder"):
                self.layout.prop(settings, name)
            self.layout.operator(LINEWORK_OT_render.bl_idname)

    _classes = (LineworkPreferences, LineworkSettings, LINEWORK_OT_render, LINEWORK_PT_panel)

    def register():
        for cls in _classes:
            bpy.utils.register_class(cls)
        bpy.types.Scene.linework = bpy.props.PointerProperty(type=LineworkSettings)

    def unregister():
        del bpy.types.Scene.linework
        for cls in reversed(_classes):
            bpy.utils.unregister_class(cls)
