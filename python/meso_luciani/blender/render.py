# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Render a MESO-LUCIANI scene in Blender (3.4, headless, Cycles on the CPU).

    blender -b --factory-startup --python python/meso_luciani/blender/render.py -- \\
        (--mesh 'OUT/surface.*.obj' | --particles DUMP) [--floor OUT/floor.obj] \\
        --out PICTURE.png [--size 960 540] [--samples 16] [--colour 0.5 0.9 0.8] \\
        [--camera perspective|front] [--look-at X Y Z] [--ortho-scale S] [--transparent] \\
        [--animation]

What it takes, in LAMMPS's coordinates (y up), turned into Blender's (z up) the way Blender's
OBJ importer turns a y-up file: (x, y, z) -> (x, -z, y).
  --mesh      the surfaces of meso_luciani.surface, a file or a quoted glob: a sequence is
              imported whole, each mesh shown on its own frame (1, 2, ...);
  --particles the last frame of a text dump (x y z columns): a sphere of diameter --De at
              every particle, instanced (one mesh, however many particles);
  --floor     a mesh drawn under it (meso_luciani.surface writes floor.obj).
A matte material of --colour, a sun and a sky light, and a camera framed on what is drawn: a
three-quarter view from above (perspective), or an orthographic view from the front (front),
centred at --look-at and --ortho-scale wide when given (the silhouette test sets both).
--animation renders every frame of a sequence to PICTURE with its number in place of '#';
otherwise the last frame goes to PICTURE.  Run from Blender's own Python: no MESO-LUCIANI import.
"""

import argparse
import glob
import math
import re
import sys

import bpy
from mathutils import Vector


def options(argv):
    parser = argparse.ArgumentParser(prog="render.py", description=__doc__.split("\n")[0])
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--mesh", help="an .obj/.ply file or a quoted glob of a sequence")
    what.add_argument("--particles", help="a LAMMPS text dump: its last frame's particles")
    parser.add_argument("--De", type=float, default=1.0, help="the particles' diameter")
    parser.add_argument("--floor", help="a mesh drawn under the scene")
    parser.add_argument("--out", required=True)
    parser.add_argument("--size", type=int, nargs=2, default=(960, 540))
    parser.add_argument("--samples", type=int, default=16)
    parser.add_argument("--colour", type=float, nargs=3, default=(0.5, 0.9, 0.8))
    parser.add_argument("--camera", choices=("perspective", "front"), default="perspective")
    parser.add_argument("--look-at", type=float, nargs=3, help="LAMMPS coordinates")
    parser.add_argument("--ortho-scale", type=float)
    parser.add_argument("--transparent", action="store_true", help="no world behind (alpha)")
    parser.add_argument("--animation", action="store_true")
    args = parser.parse_args(argv)
    if min(args.size) < 1 or args.samples < 1:
        parser.error("--size takes two whole numbers from 1, --samples one")
    return args


def to_blender(x, y, z):
    return Vector((x, -z, y))


def step_of(path):
    numbers = re.findall(r"\d+", path.rsplit("/", 1)[-1])
    return int(numbers[-1]) if numbers else -1


def import_mesh(path):
    before = set(bpy.data.objects)
    if path.endswith(".ply"):
        bpy.ops.import_mesh.ply(filepath=path)
        for obj in set(bpy.data.objects) - before:    # PLY comes in as written: turn it
            obj.rotation_euler = (math.pi / 2, 0.0, 0.0)
    else:
        bpy.ops.wm.obj_import(filepath=path)          # -Z forward, Y up: as to_blender
    new = list(set(bpy.data.objects) - before)
    if not new:
        sys.exit(f"render.py: {path}: nothing imported")
    return new


def last_frame(path):
    """The x, y, z of the last frame of a text dump."""
    lines = open(path).read().splitlines()
    starts = [k for k, line in enumerate(lines) if line.startswith("ITEM: TIMESTEP")]
    if not starts:
        sys.exit(f"render.py: {path}: not a LAMMPS text dump")
    k = starts[-1]
    n = int(lines[k + 3])
    columns = lines[k + 8].split()[2:]
    try:
        ix, iy, iz = (columns.index(c) for c in ("x", "y", "z"))
    except ValueError:
        sys.exit(f"render.py: {path}: the dump has no x y z columns ({' '.join(columns)})")
    rows = [line.split() for line in lines[k + 9:k + 9 + n]]
    return [(float(r[ix]), float(r[iy]), float(r[iz])) for r in rows]


def instanced_spheres(points, diameter):
    """One vertex per particle, a sphere instanced at each: the particles as balls."""
    mesh = bpy.data.meshes.new("particles")
    mesh.from_pydata([to_blender(*p) for p in points], [], [])
    cloud = bpy.data.objects.new("particles", mesh)
    bpy.context.collection.objects.link(cloud)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.5 * diameter, segments=16, ring_count=8)
    ball = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    ball.parent = cloud
    cloud.instance_type = "VERTS"
    return [cloud, ball]


def matte(name, colour, roughness=0.6):
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    shader = material.node_tree.nodes["Principled BSDF"]
    shader.inputs["Base Color"].default_value = (*colour, 1.0)
    shader.inputs["Roughness"].default_value = roughness
    return material


def paint(objects, material):
    for obj in objects:
        if obj.type == "MESH":
            obj.data.materials.clear()
            obj.data.materials.append(material)


def bounds(objects):
    """(lo, hi) in Blender's coordinates of what `objects` draw (instances included)."""
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    corners = []
    for instance in depsgraph.object_instances:
        source = instance.instance_object if instance.is_instance else instance.object
        if source.original not in objects and (instance.parent is None or
                                               instance.parent.original not in objects):
            continue
        corners += [instance.matrix_world @ Vector(c) for c in source.bound_box]
    lo = Vector([min(c[k] for c in corners) for k in range(3)])
    hi = Vector([max(c[k] for c in corners) for k in range(3)])
    return lo, hi


def frame_camera(args, lo, hi):
    centre = to_blender(*args.look_at) if args.look_at else 0.5 * (lo + hi)
    size = hi - lo
    data = bpy.data.cameras.new("camera")
    camera = bpy.data.objects.new("camera", data)
    bpy.context.collection.objects.link(camera)
    bpy.context.scene.camera = camera
    aspect = args.size[0] / args.size[1]
    if args.camera == "front":
        # from -y (LAMMPS +z, the front) straight on, orthographic: a picture of x and height
        data.type = "ORTHO"
        data.ortho_scale = args.ortho_scale or 1.15 * max(size.x, size.z * aspect)
        camera.location = centre + Vector((0.0, -10.0 * max(size) - 10.0, 0.0))
        camera.rotation_euler = (math.pi / 2, 0.0, 0.0)
    else:
        data.lens = 50.0
        direction = Vector((0.55, -1.0, 0.45)).normalized()
        reach = 0.5 * max(size.x, size.y, size.z * aspect)
        distance = 2.4 * reach / math.tan(0.5 * data.angle_x) + 0.5 * max(size)
        camera.location = centre + distance * direction
        camera.rotation_euler = (-direction).to_track_quat("-Z", "Y").to_euler()
    data.clip_end = 1e4


def light(transparent):
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = 3.0
    sun.rotation_euler = (math.radians(40), math.radians(15), math.radians(30))
    bpy.context.collection.objects.link(sun)
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.8, 0.85, 0.9, 1.0)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.6
    bpy.context.scene.world = world
    bpy.context.scene.render.film_transparent = transparent


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    args = options(argv)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    if args.mesh:
        files = sorted(glob.glob(args.mesh), key=step_of)
        if not files:
            sys.exit(f"render.py: no mesh matches {args.mesh!r}")
        sequence = [import_mesh(path) for path in files]
        for k, objects in enumerate(sequence, start=1):
            for obj in objects:           # each mesh of a sequence on its own frame
                for frame, hidden in ((k - 1, True), (k, False), (k + 1, True)):
                    if frame < 1 or (hidden and len(sequence) == 1):
                        continue
                    obj.hide_render = obj.hide_viewport = hidden
                    obj.keyframe_insert("hide_render", frame=frame)
                    obj.keyframe_insert("hide_viewport", frame=frame)
        drawn = [obj for objects in sequence for obj in objects]
        scene.frame_start, scene.frame_end = 1, len(sequence)
        for obj in drawn:
            if obj.type == "MESH":
                for polygon in obj.data.polygons:
                    polygon.use_smooth = True
    else:
        drawn = instanced_spheres(last_frame(args.particles), args.De)
        scene.frame_start = scene.frame_end = 1
    paint(drawn, matte("matter", args.colour))
    scene.frame_set(scene.frame_end)
    lo, hi = bounds(set(drawn))
    if args.floor:
        paint(import_mesh(args.floor), matte("floor", (0.35, 0.38, 0.42), 0.9))
    frame_camera(args, lo, hi)
    light(args.transparent)
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = args.samples
    scene.cycles.use_denoising = False       # Debian's Blender is built without OpenImageDenoise
    scene.render.resolution_x, scene.render.resolution_y = args.size
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGBA" if args.transparent else "RGB"
    scene.render.filepath = args.out
    bpy.ops.render.render(animation=args.animation, write_still=not args.animation)


main()
