# Blender's glTF importer on niff exports (not run in CI: Blender is large).
#
#   blender --background --factory-startup --python tests/blender/check.py -- OUT.png FILE.glb [FRAME]
#
# Imports FILE.glb into an empty scene, prints one line of what Blender made of it (meshes,
# armatures, skinned meshes, shape keys, actions, cameras, lights, materials, images, the
# scene's frame range), then renders frame FRAME (default: the middle of the animation) with
# Cycles on the CPU from a camera that frames every mesh, into OUT.png.
import sys
import math

import bpy
import numpy
from mathutils import Vector

# Debian's Blender 3.4 glTF importer still says numpy.bool, which numpy 1.24 (bookworm's) dropped.
if not hasattr(numpy, "bool") or "bool" not in numpy.__dict__:
    numpy.bool = bool

args = sys.argv[sys.argv.index("--") + 1:]
out, path = args[0], args[1]
frame = int(args[2]) if len(args) > 2 else None

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
scene = bpy.context.scene
objs = list(scene.objects)
meshes = [o for o in objs if o.type == "MESH"]
armatures = [o for o in objs if o.type == "ARMATURE"]
skinned = [o for o in meshes if any(m.type == "ARMATURE" for m in o.modifiers)]
shape_keys = sum(len(o.data.shape_keys.key_blocks) - 1 for o in meshes if o.data.shape_keys)
actions = list(bpy.data.actions)
frames = [int(a.frame_range[1]) for a in actions] or [0]
print("blender-check %s: %d objects, %d meshes, %d armatures (%d bones), %d skinned meshes, "
      "%d shape keys, %d actions (%s), %d cameras, %d lights, %d materials, %d images, "
      "frames %d-%d" % (
          path, len(objs), len(meshes), len(armatures),
          sum(len(a.data.bones) for a in armatures), len(skinned), shape_keys, len(actions),
          ", ".join(a.name for a in actions), sum(o.type == "CAMERA" for o in objs),
          sum(o.type == "LIGHT" for o in objs), len(bpy.data.materials), len(bpy.data.images),
          scene.frame_start, scene.frame_end))

if frame is None:
    frame = max(frames) // 2
scene.frame_set(frame)
bpy.context.view_layer.update()

# frame every mesh (evaluated, i.e. skinned and morphed) from the front-right, above
lo = Vector((1e30, 1e30, 1e30))
hi = -lo
depsgraph = bpy.context.evaluated_depsgraph_get()
for o in meshes:
    ev = o.evaluated_get(depsgraph)
    m = ev.to_mesh()
    for v in m.vertices:
        p = ev.matrix_world @ v.co
        lo = Vector(map(min, lo, p))
        hi = Vector(map(max, hi, p))
    ev.to_mesh_clear()
centre, size = (lo + hi) / 2, max((hi - lo).length, 1e-3)
cam = bpy.data.objects.new("check_camera", bpy.data.cameras.new("check_camera"))
scene.collection.objects.link(cam)
cam.location = centre + Vector((0.6, -1.0, 0.55)).normalized() * size * 1.9
cam.rotation_euler = (centre - cam.location).to_track_quat("-Z", "Y").to_euler()
cam.data.clip_end = size * 10
scene.camera = cam
sun = bpy.data.objects.new("check_sun", bpy.data.lights.new("check_sun", "SUN"))
sun.rotation_euler = (math.radians(50), 0, math.radians(30))
sun.data.energy = 3
scene.collection.objects.link(sun)
world = bpy.data.worlds.new("check_world")
world.color = (0.35, 0.35, 0.4)
scene.world = world
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = 16
scene.cycles.use_denoising = False
scene.render.resolution_x, scene.render.resolution_y = 480, 360
scene.render.filepath = out
bpy.ops.render.render(write_still=True)
print("blender-check %s: frame %d rendered to %s" % (path, frame, out))
