# Run inside Blender (blender -b --factory-startup --python THIS -- ADDON FOLDER): registers the
# add-on from its file, draws the factory scene's cube from its camera at 320x240, once loaded as
# a PNG image and once as SVG curves, and writes what Blender itself says about the camera
# (the cube's corners projected by bpy_extras.object_utils.world_to_camera_view) to
# FOLDER/blender.json for tests/blender/test_addon.py to check the drawing against.
import importlib.util
import json
import os
import sys

import bpy
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Vector

addon_path, folder = sys.argv[sys.argv.index("--") + 1:]
spec = importlib.util.spec_from_file_location("linework_addon", addon_path)
addon = importlib.util.module_from_spec(spec)
sys.modules["linework_addon"] = addon
spec.loader.exec_module(addon)
addon.register()

scene = bpy.context.scene
scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 320, 240, 100
cube = bpy.data.objects["Cube"]
for obj in bpy.context.view_layer.objects:
    obj.select_set(obj is cube)
bpy.context.view_layer.objects.active = cube
scene.linework.folder = folder
result = {"corners": [], "runs": {}}
for corner in cube.bound_box:
    p = world_to_camera_view(scene, scene.camera, cube.matrix_world @ Vector(corner))
    result["corners"].append([p.x * 320, (1.0 - p.y) * 240])  # image pixels, y down
for output in ("PNG", "SVG"):
    scene.linework.output = output
    before = set(bpy.data.objects.keys())
    status = bpy.ops.linework.render()
    run = {"status": sorted(status)}
    if output == "PNG":
        image = bpy.data.images.get("Linework drawing")
        run["image_size"] = list(image.size) if image else None
    else:
        run["curves"] = sorted(n for n in set(bpy.data.objects.keys()) - before if bpy.data.objects[n].type == "CURVE")
    result["runs"][output] = run
with open(os.path.join(folder, "blender.json"), "w") as f:
    json.dump(result, f)
