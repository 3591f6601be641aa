"""Imports a lipcart .gltf/.glb with Blender's bundled glTF importer and compares it with the
same run's CSV. Run: blender -b --factory-startup --python-exit-code 1 -P blender_import_check.py
-- FILE.(gltf|glb) FILE.csv

Blender is Z-up: its glTF importer maps glTF (x, y, z) to Blender (x, -z, y). Every marker must be
an object named after it, with a location action of one key frame per track frame whose values
(in metres) equal the CSV's mm / 1000 at every 5th frame."""
import sys

import warnings

import bpy
import numpy

# Debian 12's Blender 3.4 glTF add-on still uses numpy.bool, which numpy 1.24 removed.
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    if not hasattr(numpy, "bool"):
        numpy.bool = bool

argv = sys.argv[sys.argv.index("--") + 1:]
path, csv_path = argv[0], argv[1]
lines = open(csv_path).read().split("\n")
lines = [l for l in lines if l]
header = lines[0].split(",")
names = [h[:-2] for h in header[1::3]]
rows = [[float(v) for v in l.split(",")] for l in lines[1:]]

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
problems = []
worst = 0.0
checked = 0
for m, name in enumerate(names):
    obj = bpy.data.objects.get(name)
    if obj is None:
        problems.append("no object named " + name)
        continue
    action = obj.animation_data.action if obj.animation_data else None
    if action is None:
        problems.append(name + " has no action")
        continue
    curves = {fc.array_index: fc for fc in action.fcurves if fc.data_path == "location"}
    if sorted(curves) != [0, 1, 2]:
        problems.append(name + " lacks location curves")
        continue
    for axis, fc in curves.items():
        if len(fc.keyframe_points) != len(rows):
            problems.append("%s axis %d: %d key frames, CSV has %d rows" %
                            (name, axis, len(fc.keyframe_points), len(rows)))
            break
    for f in range(0, len(rows), 5):
        gx, gy, gz = (rows[f][1 + 3 * m + a] / 1000.0 for a in range(3))
        expected = (gx, -gz, gy)  # glTF Y-up -> Blender Z-up
        for axis in range(3):
            value = curves[axis].keyframe_points[f].co[1]
            worst = max(worst, abs(value - expected[axis]))
            checked += 1
if worst > 1e-6:
    problems.append("locations differ from the CSV by up to %g m" % worst)
for p in problems[:10]:
    print("blender_import_check: " + p)
print("blender_import_check: Blender %s imported %s: %d marker objects, %d values compared, "
      "worst error %.2g m%s" % (bpy.app.version_string, path, len(names), checked, worst,
                                "" if problems else ", matches"))
sys.exit(1 if problems else 0)
