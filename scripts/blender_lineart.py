# Blender Line Art on one mesh, timed, for scripts/bench-blender.sh (issue 18: Linework against
# the tool people would otherwise use, from the same OBJ in the same run):
#   blender -b --factory-startup --python scripts/blender_lineart.py -- MESH.obj
# Imports the OBJ, adds a scene Line Art object (Blender's defaults: contours, creases, borders,
# material lines, intersections, occlusion) and bakes it; prints one "LINEART ..." line.
import sys
import time

import bpy

start = time.perf_counter()
mesh = sys.argv[sys.argv.index("--") + 1]
for obj in list(bpy.data.objects):
    if obj.type == "MESH":
        bpy.data.objects.remove(obj)
bpy.ops.wm.obj_import(filepath=mesh)
imported = time.perf_counter()
# One frame: the bake computes every frame of the scene's range (250 in the factory scene).
bpy.context.scene.frame_start = bpy.context.scene.frame_end = 1
bpy.ops.object.gpencil_add(type="LRT_SCENE")
lineart = bpy.context.object
bpy.ops.object.lineart_bake_strokes()
baked = time.perf_counter()
strokes = sum(len(frame.strokes) for layer in lineart.data.layers for frame in layer.frames)
print(f"LINEART import {imported - start:.3f} s, line art {baked - imported:.3f} s, strokes {strokes}")
