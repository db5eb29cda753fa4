#!/usr/bin/env python3
"""Writes nico_right_arm.urdf: the seated NICO upper body, right arm and 13-joint hand.

Run from anywhere: python3 sim/model/models/generate_nico_urdf.py
The URDF is committed; this script documents how its numbers were made. Every link's
inertial is computed from its collision primitives (uniform density within the link's
mass), so masses and inertias are consistent with the geometry.
"""
import math
import os

# ---- small vector / matrix helpers (no numpy on the target machine) ----


def add(a, b):
    return [a[i] + b[i] for i in range(3)]


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def scale(a, s):
    return [x * s for x in a]


def norm(a):
    return math.sqrt(sum(x * x for x in a))


def unit(a):
    n = norm(a)
    return [x / n for x in a]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def rot_from_columns(x, y, z):
    return [[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]]


def rpy_from_rot(r):
    # URDF: R = Rz(yaw) Ry(pitch) Rx(roll)
    pitch = math.asin(max(-1.0, min(1.0, -r[2][0])))
    roll = math.atan2(r[2][1], r[2][2])
    yaw = math.atan2(r[1][0], r[0][0])
    return [roll, pitch, yaw]


def rot_z_to(v):
    """A rotation whose z axis is along v."""
    z = unit(v)
    helper = [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0]
    x = unit(cross(helper, z))
    y = cross(z, x)
    return rot_from_columns(x, y, z)


IDENTITY = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]

# ---- primitives: (kind, dims, xyz, R) ; capsule dims = (radius, length between caps) ----


def volume(p):
    kind, d = p[0], p[1]
    if kind == "box":
        return d[0] * d[1] * d[2]
    if kind == "sphere":
        return 4.0 / 3.0 * math.pi * d[0] ** 3
    if kind == "cylinder":
        return math.pi * d[0] ** 2 * d[1]
    if kind == "capsule":
        return math.pi * d[0] ** 2 * d[1] + 4.0 / 3.0 * math.pi * d[0] ** 3
    raise ValueError(kind)


def local_inertia(p, m):
    """Inertia about the primitive's centre in its own axes (as ODE's dMassSet*)."""
    kind, d = p[0], p[1]
    if kind == "box":
        a, b, c = d
        return [m / 12 * (b * b + c * c), m / 12 * (a * a + c * c), m / 12 * (a * a + b * b)]
    if kind == "sphere":
        i = 0.4 * m * d[0] ** 2
        return [i, i, i]
    if kind == "cylinder":
        r, h = d
        i = m * (3 * r * r + h * h) / 12
        return [i, i, 0.5 * m * r * r]
    if kind == "capsule":
        r, l = d
        v1 = math.pi * r * r * l
        v2 = 4.0 / 3.0 * math.pi * r ** 3
        m1 = m * v1 / (v1 + v2)
        m2 = m * v2 / (v1 + v2)
        ia = m1 * (0.25 * r * r + l * l / 12) + m2 * (0.4 * r * r + 0.375 * r * l + 0.25 * l * l)
        return [ia, ia, (0.5 * m1 + 0.4 * m2) * r * r]
    raise ValueError(kind)


def composite_inertial(prims, mass):
    vols = [volume(p) for p in prims]
    total = sum(vols)
    masses = [mass * v / total for v in vols]
    com = [0.0, 0.0, 0.0]
    for p, m in zip(prims, masses):
        com = add(com, scale(p[2], m / mass))
    inertia = [[0.0] * 3 for _ in range(3)]
    for p, m in zip(prims, masses):
        diag = local_inertia(p, m)
        r = p[3]
        i_local = [[diag[0], 0, 0], [0, diag[1], 0], [0, 0, diag[2]]]
        i_rot = matmul(matmul(r, i_local), transpose(r))
        c = sub(p[2], com)
        cc = dot(c, c)
        for i in range(3):
            for j in range(3):
                inertia[i][j] += i_rot[i][j] + m * ((cc if i == j else 0.0) - c[i] * c[j])
    return com, inertia


def fmt(v):
    return " ".join("%.6g" % (0.0 if abs(x) < 1e-12 else x) for x in v)


def segment_capsule(v, radius, trim=0.0):
    """A capsule along vector v from the link origin, trimmed at both ends."""
    length = max(norm(v) - 2 * trim, 1e-3)
    return ("capsule", [radius, length], scale(v, 0.5), rot_z_to(v))


# ---- the model ----
out = []
links = []   # (name, colour, mass, prims)
joints = []  # dicts


def link(name, colour, mass, prims):
    links.append((name, colour, mass, prims))


def joint(name, parent, child, xyz, rpy, axis, lower_deg, upper_deg, effort, velocity,
          mimic=None, kind="revolute"):
    joints.append(dict(name=name, parent=parent, child=child, xyz=xyz, rpy=rpy, axis=axis,
                       lower=math.radians(lower_deg), upper=math.radians(upper_deg),
                       effort=effort, velocity=velocity, mimic=mimic, kind=kind))


# Torso (root, fixed: it is the world frame W). Seated: the torso origin is the facts'
# torso frame, 0.749 m below the right shoulder joint.
link("torso", "body", 6.0, [
    ("box", [0.10, 0.17, 0.26], [-0.01, 0.0, 0.62], IDENTITY),        # trunk
    ("cylinder", [0.025, 0.07], [-0.01, 0.0, 0.79], IDENTITY),        # neck
    ("sphere", [0.075], [-0.01, 0.0, 0.895], IDENTITY),               # head
    ("box", [0.14, 0.20, 0.10], [-0.01, 0.0, 0.44], IDENTITY),        # pelvis on the seat
    ("capsule", [0.028, 0.30], [0.02, 0.145, 0.57], IDENTITY),        # left arm, resting
])

ARM = [
    # name, parent, child, xyz, rpy, axis, real limits (deg), effort
    ("r_shoulder_z", "torso", "r_shoulder", [0.026783, -0.049912, 0.748809], [0, 0, -0.20444],
     [0, 0, 1], -75, 55, 12),
    ("r_shoulder_y", "r_shoulder", "r_collarbone", [0.026211, -0.018056, 0.037],
     [0, 0, 0.20444], [0, -1, 0], -30, 100, 12),
    ("r_arm_x", "r_collarbone", "r_upper_arm", [0.0245, -0.073664, -0.022853], [0, 0, 0],
     [1, 0, 0], -118, 87, 8),
    ("r_elbow_y", "r_upper_arm", "r_lower_arm", [-0.023001, -0.024001, -0.1732], [0, 0, 0],
     [0, 1, 0], -100, 0, 8),
    ("r_wrist_z", "r_lower_arm", "r_wrist", [0, 0.0102, -0.12605], [0, 0, 0.028946], [0, 0, 1],
     -80, 80, 3),
    ("r_wrist_x", "r_wrist", "r_palm", [0.023416, 0.006052, -0.070337], [-0.433097, 0, 0],
     [1, 0, 0], 0, 50, 3),
]
# Link masses (kg): CAD plastic masses plus the servo each link carries.
ARM_LINKS = {
    "r_shoulder": (0.15, 0.024),
    "r_collarbone": (0.10, 0.022),
    "r_upper_arm": (0.30, 0.026),
    "r_lower_arm": (0.20, 0.022),
    "r_wrist": (0.08, 0.018),
}
for i, (name, parent, child, xyz, rpy, axis, lo, hi, effort) in enumerate(ARM):
    joint(name, parent, child, xyz, rpy, axis, lo, hi, effort, 2.0)
    if child in ARM_LINKS:
        mass, radius = ARM_LINKS[child]
        nxt = ARM[i + 1][3]
        link(child, "arm", mass, [segment_capsule(nxt, radius)])

# Palm (frame at r_wrist_x): fingers along -z, palm normal +y (inner surface at y = +0.009),
# thumb on the +x side.
PALM_THICKNESS = 0.018
FINGER_BASE_Z = -0.042
link("r_palm", "hand", 0.06, [("box", [0.05, PALM_THICKNESS, 0.040], [0.0, 0.0, -0.022], IDENTITY)])

SEG = 0.016        # finger segment length (facts: 0.016 m)
FINGER_R = 0.0065  # finger capsule radius
FINGER_MASS = [0.008, 0.006, 0.005]
SEG_NAMES = ["proximal", "middle", "distal"]


def finger_segment_prims(length):
    return [("capsule", [FINGER_R, length - 0.006], [0, 0, -length / 2], IDENTITY)]


for finger, x, mimic_base in (("index", 0.016, "r_index_1"), ("middle", 0.0, "r_middle_1"),
                              ("pinky", -0.016, "r_middle_1")):
    parent = "r_palm"
    for k in range(3):
        child = "r_%s_%s" % (finger, SEG_NAMES[k])
        xyz = [x, 0.0, FINGER_BASE_Z] if k == 0 else [0.0, 0.0, -SEG]
        jname = "r_%s_%d" % (finger, k + 1)
        mimic = None if jname == mimic_base else (mimic_base, 1.0)
        joint(jname, parent, child, xyz, [0, 0, 0], [1, 0, 0], 0, 60, 0.4, 6.0, mimic)
        link(child, "hand", FINGER_MASS[k], finger_segment_prims(SEG))
        parent = child

# Thumb: base on the palm's +x side near the wrist, hanging along the fingers at q = 0.
# r_thumb_1 (axis +x) swings it out of the palm plane into opposition in front of the
# palm (positive) or behind it (negative); r_thumb_2..4 (axis -y of the thumb frames,
# negative closes) fold it across the front of the palm towards the fingers.
THUMB_BASE = [0.026, 0.005, -0.012]
THUMB_BASE_LEN = 0.012
THUMB_SEGS = [0.020, 0.016, 0.016]
joint("r_thumb_1", "r_palm", "r_thumb_base", THUMB_BASE, [0, 0, 0], [1, 0, 0], -50, 70, 0.4, 6.0)
link("r_thumb_base", "hand", 0.008, finger_segment_prims(THUMB_BASE_LEN + 0.004))
thumb_names = ["r_thumb_proximal", "r_thumb_middle", "r_thumb_distal"]
parent = "r_thumb_base"
for k in range(3):
    jname = "r_thumb_%d" % (k + 2)
    if k == 0:
        xyz, lo, mimic = [0.0, 0.0, -THUMB_BASE_LEN], -60, None
    else:
        xyz, lo, mimic = [0.0, 0.0, -THUMB_SEGS[k - 1]], -15, ("r_thumb_2", 0.25)
    joint(jname, parent, thumb_names[k], xyz, [0, 0, 0], [0, -1, 0], lo, 0, 0.4, 6.0, mimic)
    link(thumb_names[k], "hand", [0.008, 0.006, 0.005][k], finger_segment_prims(THUMB_SEGS[k]))
    parent = thumb_names[k]

# ---- write ----
out.append('<?xml version="1.0"?>')
out.append("<!--")
out.append("  nico_right_arm.urdf: seated NICO upper body, right arm (6 revolute joints) and")
out.append("  13-joint hand, for nicobench. Generated by generate_nico_urdf.py (do not edit).")
out.append("  Kinematics after NICO-software, Knowledge Technology group, University of Hamburg")
out.append("  (Kerzel et al., RO-MAN 2017); arm limits are the real-robot limits; the hand follows")
out.append("  the Unity NICO model's 13 joints; <mimic> records the synergy couplings (the")
out.append("  controller enforces them). Geometry: own primitives. A <collision> named")
out.append("  'capsule...' holding a <cylinder> is a capsule (length = distance between the cap")
out.append("  centres). Inertials are computed from the collision primitives.")
out.append("  Frames: the root link 'torso' is the world frame (z up, x forward, y left).")
out.append("-->")
out.append('<robot name="nico_right_arm">')
colours = {"body": "0.55 0.57 0.60 1", "arm": "0.92 0.92 0.90 1", "hand": "0.95 0.78 0.60 1"}
for name, rgba in colours.items():
    out.append('  <material name="%s"><color rgba="%s"/></material>' % (name, rgba))
for name, colour, mass, prims in links:
    com, inertia = composite_inertial(prims, mass)
    out.append('  <link name="%s">' % name)
    out.append("    <inertial>")
    out.append('      <origin xyz="%s" rpy="0 0 0"/>' % fmt(com))
    out.append('      <mass value="%.6g"/>' % mass)
    out.append('      <inertia ixx="%.6g" ixy="%.6g" ixz="%.6g" iyy="%.6g" iyz="%.6g" izz="%.6g"/>'
               % (inertia[0][0], inertia[0][1], inertia[0][2], inertia[1][1], inertia[1][2],
                  inertia[2][2]))
    out.append("    </inertial>")
    for i, (kind, d, xyz, r) in enumerate(prims):
        if kind == "box":
            geom = '<box size="%s"/>' % fmt(d)
        elif kind == "sphere":
            geom = '<sphere radius="%.6g"/>' % d[0]
        else:
            geom = '<cylinder radius="%.6g" length="%.6g"/>' % (d[0], d[1])
        cname = ("capsule_%d" if kind == "capsule" else kind + "_%d") % i
        origin = '<origin xyz="%s" rpy="%s"/>' % (fmt(xyz), fmt(rpy_from_rot(r)))
        out.append('    <visual name="%s">%s<geometry>%s</geometry><material name="%s"/></visual>'
                   % (cname, origin, geom, colour))
        out.append('    <collision name="%s">%s<geometry>%s</geometry></collision>'
                   % (cname, origin, geom))
    out.append("  </link>")
for j in joints:
    out.append('  <joint name="%s" type="%s">' % (j["name"], j["kind"]))
    out.append('    <parent link="%s"/>' % j["parent"])
    out.append('    <child link="%s"/>' % j["child"])
    out.append('    <origin xyz="%s" rpy="%s"/>' % (fmt(j["xyz"]), fmt(j["rpy"])))
    out.append('    <axis xyz="%s"/>' % fmt(j["axis"]))
    out.append('    <limit lower="%.6f" upper="%.6f" effort="%g" velocity="%g"/>'
               % (j["lower"], j["upper"], j["effort"], j["velocity"]))
    if j["mimic"]:
        out.append('    <mimic joint="%s" multiplier="%g" offset="0"/>' % j["mimic"])
    out.append("  </joint>")
out.append("</robot>")

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "nico_right_arm.urdf")
with open(path, "w") as f:
    f.write("\n".join(out) + "\n")
print("wrote", path, len(links), "links", len(joints), "joints")
