# Blender Freestyle and Linework from one camera, for a side-by-side look (README "Against Blender"):
#   blender -b --factory-startup --python scripts/blender_freestyle_compare.py -- \
#       MESH.obj FREESTYLE.png LINEWORK.png blender/linework_addon.py build/apps/linework
# Imports the OBJ, frames it with a 50 mm camera (azimuth 35, elevation 25), renders Freestyle's
# visible silhouettes, borders and creases (Cycles, one sample, surfaces held out, so the PNG has
# the lines alone on transparent), then runs Linework with the add-on's translation of the same
# camera (--eye/--target/--up/--fov) at the same size, lines alone, transparent.
import importlib.util
import math
import subprocess
import sys
import time

import bpy
from mathutils import Vector

mesh, freestyle_png, linework_png, addon_path, linework = sys.argv[sys.argv.index("--") + 1:]
spec = importlib.util.spec_from_file_location("linework_addon", addon_path)
addon = importlib.util.module_from_spec(spec)
spec.loader.exec_module(addon)

for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj)
bpy.ops.wm.obj_import(filepath=mesh)
meshes = [o for o in bpy.data.objects if o.type == "MESH"]
corners = [o.matrix_world @ Vector(c) for o in meshes for c in o.bound_box]
lo = Vector([min(p[i] for p in corners) for i in range(3)])
hi = Vector([max(p[i] for p in corners) for i in range(3)])
centre, radius = (lo + hi) / 2, (hi - lo).length / 2

width, height = 1000, 750
scene = bpy.context.scene
camera_data = bpy.data.cameras.new("camera")
camera_data.lens = 50
camera = bpy.data.objects.new("camera", camera_data)
scene.collection.objects.link(camera)
azimuth, elevation = math.radians(35), math.radians(25)
towards_eye = Vector((math.cos(elevation) * math.sin(azimuth), -math.cos(elevation) * math.cos(azimuth),
                      math.sin(elevation)))
fov = addon.vertical_fov_degrees(50, camera_data.sensor_width, camera_data.sensor_height, camera_data.sensor_fit,
                                 width, height)
camera.location = centre + towards_eye * (radius / math.sin(math.radians(fov) / 2) * 1.05)
camera.rotation_euler = (-towards_eye).to_track_quat("-Z", "Y").to_euler()
scene.camera = camera

scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = width, height, 100
scene.render.engine = "CYCLES"
scene.cycles.samples = 1
scene.cycles.device = "CPU"
scene.cycles.use_denoising = False  # Debian's Blender is built without OpenImageDenoise
scene.render.film_transparent = True
scene.render.use_freestyle = True
scene.render.line_thickness_mode = "ABSOLUTE"
scene.render.line_thickness = 2.0
holdout = bpy.data.materials.new("holdout")
holdout.use_nodes = True
nodes = holdout.node_tree.nodes
nodes.clear()
holdout.node_tree.links.new(nodes.new("ShaderNodeHoldout").outputs[0],
                            nodes.new("ShaderNodeOutputMaterial").inputs["Surface"])
for obj in meshes:
    obj.data.materials.clear()
    obj.data.materials.append(holdout)
lineset = scene.view_layers[0].freestyle_settings.linesets[0]
lineset.select_by_visibility = True
lineset.visibility = "VISIBLE"
lineset.select_silhouette = lineset.select_border = lineset.select_crease = True
scene.render.filepath = freestyle_png
start = time.perf_counter()
bpy.ops.render.render(write_still=True)
print(f"FREESTYLE {time.perf_counter() - start:.2f} s")

camera_args = addon.camera_arguments(camera.matrix_world, "PERSP", 50, camera_data.sensor_width,
                                     camera_data.sensor_height, camera_data.sensor_fit, 1, width, height)
command = [linework, "render", mesh, "--size", f"{width}x{height}", "--style", "none", "-q", "--transparent",
           *camera_args, "-o", linework_png]
start = time.perf_counter()
subprocess.run(command, check=True)
print(f"LINEWORK {time.perf_counter() - start:.2f} s: {' '.join(command)}")
