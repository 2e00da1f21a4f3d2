# Builds an nkrender scene file (tests/scenes/smallpt_quad_light.json) in Blender and renders it with Cycles at
# several sample counts in one process, timing each render's process CPU seconds (all threads).
#
#   blender -b --factory-startup --python bench/cycles/smallpt_box.py -- SCENE.json OUT_DIR F0_R,F0_G,F0_B \
#       WIDTH HEIGHT THREADS NAME:SPP:SEED ...
#
# Writes OUT_DIR/NAME.exr (linear, scene-referred Rec.709 = nkrender's linear sRGB) per render and
# OUT_DIR/cycles_times.tsv (name, spp, seed, cpu seconds, wall seconds). Persistent data keeps the BVH between
# renders, so a render's CPU time is the sampling plus the scene sync that a 1-sample render also pays.
#
# The translation, object by object (nkrender's semantics from lib/render/scene_file.cpp):
# - spheres of radius >= 1000 (smallpt's walls) become a grid patch whose vertices lie on the sphere, 128 x 128 cells
#   over +-3300 units (the cells' sagitta is under 0.005 units; the patches meet where the spheres do, so the room is
#   closed as in smallpt);
# - the other spheres are true spheres, Cycles' point primitive (one point of that radius, via geometry nodes), but
#   glass ones: Cycles culls a point's back face, so those are a smooth-shaded icosphere of 81920 faces;
# - quads are one quadrilateral; an emitting quad emits on its front side (u x v) only, as nkrender's;
# - diffuse: Diffuse BSDF (roughness 0: Lambert); dielectric: Glass BSDF, sharp, nkrender's IOR; metal: Principled,
#   metallic 1, roughness 0, base colour = the LUT's F0 (Cycles 3.4's metallic Fresnel is a Schlick-like blend from
#   F0 to white, an approximation of the LUT's measured curve).
import json
import math
import sys
import time

import bmesh
import bpy
from mathutils import Matrix, Vector

BIG_RADIUS = 1000.0
PATCH_HALF = 3300.0
PATCH_CELLS = 128


def args():
    a = sys.argv[sys.argv.index("--") + 1:]
    renders = []
    for spec in a[6:]:
        name, spp, seed = spec.split(":")
        renders.append((name, int(spp), int(seed)))
    return a[0], a[1], [float(x) for x in a[2].split(",")], int(a[3]), int(a[4]), int(a[5]), renders


def reset():
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o, do_unlink=True)


def node_material(name):
    """A new node material with nothing but its output node: (material, node tree, output)."""
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    m.node_tree.nodes.clear()
    return m, m.node_tree, m.node_tree.nodes.new("ShaderNodeOutputMaterial")


def diffuse(name, albedo, emission=None, one_sided=False):
    m, nt, out = node_material(name)
    if emission is not None and max(emission) > 0:
        # An emitter of albedo 0 (nkrender's lamp): emission only, front side only (strength x (1 - backfacing)).
        em = nt.nodes.new("ShaderNodeEmission")
        em.inputs["Color"].default_value = (*emission, 1)
        em.inputs["Strength"].default_value = 1.0
        geo = nt.nodes.new("ShaderNodeNewGeometry")
        inv = nt.nodes.new("ShaderNodeMath")
        inv.operation = "SUBTRACT"
        inv.inputs[0].default_value = 1.0
        nt.links.new(geo.outputs["Backfacing"], inv.inputs[1])
        nt.links.new(inv.outputs[0], em.inputs["Strength"])
        nt.links.new(em.outputs[0], out.inputs["Surface"])
        if max(albedo) > 0:
            raise SystemExit("cycles: an emitter with a non-zero albedo is not translated")
        return m
    d = nt.nodes.new("ShaderNodeBsdfDiffuse")
    d.inputs["Color"].default_value = (*albedo, 1)
    d.inputs["Roughness"].default_value = 0.0
    nt.links.new(d.outputs[0], out.inputs["Surface"])
    return m


def glass(name, ior):
    m, nt, out = node_material(name)
    g = nt.nodes.new("ShaderNodeBsdfGlass")
    g.distribution = "SHARP"
    g.inputs["Color"].default_value = (1, 1, 1, 1)
    g.inputs["IOR"].default_value = ior
    nt.links.new(g.outputs[0], out.inputs["Surface"])
    return m


def metal(name, f0):
    m, nt, out = node_material(name)
    p = nt.nodes.new("ShaderNodeBsdfPrincipled")
    p.distribution = "GGX"
    p.inputs["Base Color"].default_value = (*f0, 1)
    p.inputs["Metallic"].default_value = 1.0
    p.inputs["Roughness"].default_value = 0.0
    nt.links.new(p.outputs[0], out.inputs["Surface"])
    return m


def material(spec, named, f0, cache):
    key = json.dumps(spec, sort_keys=True)
    if key in cache:
        return cache[key]
    s = named[spec] if isinstance(spec, str) else spec
    label = spec if isinstance(spec, str) else "m%d" % len(cache)
    if "metal" in s:
        if s.get("roughness", 0) or s.get("scratches", 0):
            raise SystemExit("cycles: only smooth metals are translated")
        m = metal(label, f0)
    elif s.get("type") == "dielectric":
        m = glass("glass_" + label, s.get("ior", 1.5))
    elif s.get("type") == "diffuse":
        m = diffuse(label, s["albedo"], s.get("emission"))
    else:
        raise SystemExit("cycles: material %s is not translated" % key)
    cache[key] = m
    return m


def link(name, mesh, mat):
    mesh.materials.append(mat)
    o = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(o)
    return o


def wall_patch(name, c, r, mat):
    # The sphere's surface facing the room: the room lies inside every wall sphere, so each patch is the cap nearest
    # the box's centre (50, 40.8, 81.6), parametrised on the tangent plane there and projected onto the sphere.
    centre = Vector((50, 40.8, 81.6))
    c = Vector(c)
    n = (centre - c).normalized()
    t1 = n.cross(Vector((0, 0, 1)) if abs(n.z) < 0.9 else Vector((1, 0, 0))).normalized()
    t2 = n.cross(t1)
    verts, faces, k = [], [], PATCH_CELLS
    for i in range(k + 1):
        for j in range(k + 1):
            a, b = PATCH_HALF * (2 * i / k - 1), PATCH_HALF * (2 * j / k - 1)
            verts.append(c + r * (r * n + a * t1 + b * t2).normalized())
    for i in range(k):
        for j in range(k):
            q = i * (k + 1) + j
            faces.append((q, q + k + 1, q + k + 2, q + 1))
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(v) for v in verts], [], faces)
    return link(name, mesh, mat)


def true_sphere(name, c, r, mat):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(c)], [], [])
    o = link(name, mesh, mat)
    ng = bpy.data.node_groups.new(name + "_points", "GeometryNodeTree")
    ng.inputs.new("NodeSocketGeometry", "Geometry")
    ng.outputs.new("NodeSocketGeometry", "Geometry")
    gi, go = ng.nodes.new("NodeGroupInput"), ng.nodes.new("NodeGroupOutput")
    pts = ng.nodes.new("GeometryNodeMeshToPoints")
    pts.inputs["Radius"].default_value = r
    sm = ng.nodes.new("GeometryNodeSetMaterial")
    sm.inputs["Material"].default_value = mat
    ng.links.new(gi.outputs[0], pts.inputs["Mesh"])
    ng.links.new(pts.outputs["Points"], sm.inputs["Geometry"])
    ng.links.new(sm.outputs["Geometry"], go.inputs[0])
    mod = o.modifiers.new("points", "NODES")
    mod.node_group = ng
    return o


def mesh_sphere(name, c, r, mat):
    # For glass: Cycles' point spheres are back-face culled (kernel/geom/point_intersect.h), so a ray inside one
    # never leaves it. An icosphere of 81920 faces, smooth shaded: its facets deviate from the sphere by < 0.003 r.
    bm = bmesh.new()
    bmesh.ops.create_icosphere(bm, subdivisions=6, radius=r)
    mesh = bpy.data.meshes.new(name)
    bm.to_mesh(mesh)
    bm.free()
    for poly in mesh.polygons:
        poly.use_smooth = True
    o = link(name, mesh, mat)
    o.location = c
    return o


def quad(name, p, u, v, mat):
    p, u, v = Vector(p), Vector(u), Vector(v)
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(p), tuple(p + u), tuple(p + u + v), tuple(p + v)], [], [(0, 1, 2, 3)])
    return link(name, mesh, mat)  # the face's normal is u x v: nkrender's front


def camera(spec, width, height):
    pos, at = Vector(spec["position"]), Vector(spec["look_at"])
    cam = bpy.data.cameras.new("camera")
    cam.sensor_fit = "VERTICAL"
    cam.sensor_height = 24.0
    cam.lens = cam.sensor_height / (2 * math.tan(math.radians(spec.get("fov", 40)) / 2))  # vertical fov
    cam.clip_start, cam.clip_end = 1e-3, 1e6
    o = bpy.data.objects.new("camera", cam)
    o.location = pos
    # Blender's camera looks down its -z with +y up; nkrender's up is world +y (lib/render/camera.h).
    back = (pos - at).normalized()
    right = Vector((0, 1, 0)).cross(back).normalized()
    up = back.cross(right)
    o.rotation_mode = "QUATERNION"
    o.rotation_quaternion = Matrix((right, up, back)).transposed().to_quaternion()
    bpy.context.scene.collection.objects.link(o)
    bpy.context.scene.camera = o
    if spec.get("aperture", 0):
        raise SystemExit("cycles: a lens aperture is not translated")


def build(scene_path, f0, width, height):
    reset()
    with open(scene_path) as f:
        sc = json.load(f)
    named, cache = sc.get("materials", {}), {}
    for i, ob in enumerate(sc["objects"]):
        m = material(ob["material"], named, f0, cache)
        if ob["type"] == "sphere" and ob["radius"] >= BIG_RADIUS:
            wall_patch("wall%d" % i, ob["center"], ob["radius"], m)
        elif ob["type"] == "sphere" and m.name.startswith("glass"):
            mesh_sphere("sphere%d" % i, ob["center"], ob["radius"], m)
        elif ob["type"] == "sphere":
            true_sphere("sphere%d" % i, ob["center"], ob["radius"], m)
        elif ob["type"] == "quad":
            quad("quad%d" % i, ob["corner"], ob["u"], ob["v"], m)
        else:
            raise SystemExit("cycles: object type %s is not translated" % ob["type"])
    camera(sc["camera"], width, height)
    if sc.get("environment", [0, 0, 0]) != [0, 0, 0]:
        raise SystemExit("cycles: only a black environment is translated")


def settings(width, height, threads):
    s = bpy.context.scene
    s.render.engine = "CYCLES"
    c = s.cycles
    c.device = "CPU"
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0
    c.light_sampling_threshold = 0.0  # no probabilistic termination of light samples
    c.blur_glossy = 0.0
    c.caustics_reflective = c.caustics_refractive = True
    c.max_bounces = c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = 8  # nkrender --max-depth 8
    c.transparent_max_bounces, c.volume_bounces = 8, 0
    c.min_light_bounces = 3  # Russian roulette after 3 bounces, as nkrender's rr_depth
    c.min_transparent_bounces = 0
    c.filter_type, c.filter_width = "BOX", 1.0  # nkrender: uniform over the pixel
    c.use_animated_seed = False
    s.render.resolution_x, s.render.resolution_y, s.render.resolution_percentage = width, height, 100
    s.render.threads_mode, s.render.threads = "FIXED", threads
    s.render.use_persistent_data = True
    s.render.film_transparent = False
    s.view_settings.view_transform, s.view_settings.look = "Standard", "None"
    s.view_settings.exposure, s.view_settings.gamma = 0.0, 1.0
    s.render.image_settings.file_format = "OPEN_EXR"
    s.render.image_settings.color_depth = "32"
    s.render.image_settings.exr_codec = "ZIP"
    w = bpy.data.worlds.new("black")
    w.use_nodes = True
    w.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
    s.world = w


def main():
    scene_path, out_dir, f0, width, height, threads, renders = args()
    build(scene_path, f0, width, height)
    settings(width, height, threads)
    s = bpy.context.scene
    print("cycles: sampling pattern %s, %d objects" % (s.cycles.sampling_pattern, len(bpy.data.objects)))
    rows = []
    for name, spp, seed in renders:
        s.cycles.samples, s.cycles.seed = spp, seed
        s.render.filepath = "%s/%s.exr" % (out_dir, name)
        cpu0, wall0 = time.process_time(), time.perf_counter()
        bpy.ops.render.render(write_still=True)
        cpu, wall = time.process_time() - cpu0, time.perf_counter() - wall0
        rows.append("%s\t%d\t%d\t%.4f\t%.4f" % (name, spp, seed, cpu, wall))
        print("cycles: %s, %d spp, seed %d: %.2f CPU s, %.2f s" % (name, spp, seed, cpu, wall))
    with open(out_dir + "/cycles_times.tsv", "w") as f:
        f.write("name\tspp\tseed\tcpu_s\twall_s\n" + "\n".join(rows) + "\n")


main()
