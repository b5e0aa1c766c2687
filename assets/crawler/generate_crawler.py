#!/usr/bin/python3
"""Writes assets/crawler/crawler.urdf and its meshes (run from anywhere; rewrites in place).

The crawler of Kanazawa, Sato, Morita 2025 as in the authors' crawler_gazebo default
(DESIGN.md): body tracks 0.45 m between pulley axes, 0.10 m wide either side of a 0.24 m gap,
pulley radius r_p = 0.082 m, flippers 0.29 m (joint axis to tip-pulley axis) at x = +-0.225,
y = +-0.23, about 47 kg (5 kg base, 2 x 15 kg body tracks, 4 x 3 kg flippers).

Frames: the robot frame R is base_link. Its origin is on the pulley axis line, midway between
the front and rear axes and between the tracks, so on flat ground it sits r_p above the ground
(this makes Eq. 16 give zero pitch on flat ground with the map raised by r_p, DESIGN.md).
Flipper links have their origin on the joint axis; at angle 0 they point straight out along
+x (front) or -x (rear). Joint axes are -y (front) and +y (rear) so that a positive angle
raises the tip for all four (Eq. 25 convention).

Belts are convex pieces (OBJ meshes) of a "stadium" prism: a track is split into 3 pieces and a
flipper into 2, because Bullet keeps at most 4 contact points per piece and terrain. Their side
edges are chamfered at 45 degrees (CHAMFER): a piece of debris beside a track or a flipper meets a
slope that lifts the belt on to it or slides it aside, not a square edge that hooks it (issue 17).
The chassis between the tracks is a convex prism (CHASSIS_PROFILE) whose bottom stands 1 cm above
the pulley axes, 9.2 cm above flat ground: whatever passes under the pulleys passes under the
chassis, with the body pitched up to 4 degrees, and its nose and tail are bevelled up from there so
that what is taller meets a 22 degree slope the robot rides up, never a wall (the first chassis was
a box reaching down to 3.4 cm, whose vertical front snagged on 3 cm debris; the second's bottom at
6.8 cm high-centred the baselines on pieces of 7.3-8.2 cm, below the axles, issue 17).
Flippers are constant radius r_p along their length (the paper's controller models the swept
volume of a flipper as a cylinder of radius r_p, Eq. 1), so the controller's model is exact.
Inertias come from the solid geometry at uniform density (numerical integration below).
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
MESH_DIR = os.path.join(HERE, "meshes")

R_P = 0.082          # pulley radius, m
HALF_AXES = 0.225    # body pulley axes at x = +-0.225 m
TRACK_W = 0.10       # main track width, m
TRACK_Y = 0.17       # main track centre line |y| (gap 0.24 m + 0.10 m / 2)
FLIP_L = 0.29        # flipper length, joint axis to tip axis, m
FLIP_W = 0.06        # flipper belt width, m
FLIP_Y = 0.23        # flipper joint |y|; the flipper spans |y| in [0.23, 0.29]
SEG = 40             # polygon segments per full circle
M_BASE, M_TRACK, M_FLIP = 5.0, 15.0, 3.0
CHAMFER = 0.012      # 45-degree chamfer of every belt's side edges, m
# Chassis: a prism across y (|y| <= CHASSIS_HALF_Y, between the tracks) over this convex
# profile in (x, z) of R, counter-clockwise. The bottom at z = +0.01 is 0.092 m above flat ground
# (R is r_p = 0.082 above it), 1 cm above the pulley axes (z = 0); the bevels rise 0.04 m over
# 0.10 m (22 degrees) from x = +-0.15 to the ends at x = +-0.25, z = 0.05; the top stays at
# z = 0.09 where the LiDAR mast stands (LIDAR_Z).
CHASSIS_PROFILE = [(-0.15, 0.01), (0.15, 0.01), (0.25, 0.05), (0.25, 0.09), (-0.25, 0.09),
                   (-0.25, 0.05)]
CHASSIS_HALF_Y = 0.12
LIDAR_Z = 0.15       # LiDAR origin in R: 0.06 above the chassis top
EFFORT, VELOCITY = 100.0, 1.5        # N m, rad/s (see robot.yaml for the motor they stand for)
LIMIT = math.radians(70.0)


def stadium_polygon(xa, xb, r, x0, x1):
    """Counter-clockwise (seen from +y looking toward -y is clockwise; we only need a consistent
    order) polygon in (x, z) of the stadium {circles of radius r at xa and xb, hull} clipped to
    x0 <= x <= x1."""
    pts = []
    # Boundary of the full stadium, counter-clockwise in the (x, z) plane.
    for i in range(SEG // 2 + 1):               # front arc, from bottom (-pi/2) to top (pi/2)
        a = -math.pi / 2 + math.pi * i / (SEG // 2)
        pts.append((xb + r * math.cos(a), r * math.sin(a)))
    for i in range(SEG // 2 + 1):               # rear arc, from top to bottom
        a = math.pi / 2 + math.pi * i / (SEG // 2)
        pts.append((xa + r * math.cos(a), r * math.sin(a)))
    # Clip against x >= x0 and x <= x1 (Sutherland-Hodgman).
    def clip(poly, inside, cut):
        out = []
        for i in range(len(poly)):
            p, q = poly[i], poly[(i + 1) % len(poly)]
            if inside(q):
                if not inside(p):
                    out.append(cut(p, q))
                out.append(q)
            elif inside(p):
                out.append(cut(p, q))
        return out

    def cut_x(xc):
        def f(p, q):
            t = (xc - p[0]) / (q[0] - p[0])
            return (xc, p[1] + t * (q[1] - p[1]))
        return f

    pts = clip(pts, lambda p: p[0] >= x0 - 1e-12, cut_x(x0))
    pts = clip(pts, lambda p: p[0] <= x1 + 1e-12, cut_x(x1))
    # Drop duplicates.
    clean = []
    for p in pts:
        if not clean or abs(p[0] - clean[-1][0]) + abs(p[1] - clean[-1][1]) > 1e-9:
            clean.append(p)
    if abs(clean[0][0] - clean[-1][0]) + abs(clean[0][1] - clean[-1][1]) < 1e-9:
        clean.pop()
    return clean


def write_prism_obj(path, poly, y0, y1):
    """Extrudes polygon (x, z), counter-clockwise in (x, z), from y0 to y1 (y0 < y1); faces
    point outward."""
    n = len(poly)
    with open(path, "w") as f:
        f.write("# generated by generate_crawler.py; metres, link frame\n")
        for (x, z) in poly:
            f.write("v %.6f %.6f %.6f\n" % (x, y0, z))
        for (x, z) in poly:
            f.write("v %.6f %.6f %.6f\n" % (x, y1, z))
        # (x, z) counter-clockwise seen with z up and x right means looking from -y toward +y
        # (since x cross z = -y). The cap at y0 faces -y: keep the order there.
        for i in range(1, n - 1):
            f.write("f %d %d %d\n" % (1, 1 + i, 2 + i))
        for i in range(1, n - 1):
            f.write("f %d %d %d\n" % (n + 1, n + 2 + i, n + 1 + i))
        for i in range(n):
            j = (i + 1) % n
            a, b, c, d = 1 + i, 1 + j, n + 1 + j, n + 1 + i
            f.write("f %d %d %d\n" % (a, d, c))
            f.write("f %d %d %d\n" % (a, c, b))


def inset_polygon(poly, xa, xb, r, c):
    """The stadium outline `poly` (centres (xa, 0) and (xb, 0), radius r) moved inward by c:
    each vertex towards its nearest point on the centre segment, so vertex i of the result
    belongs to vertex i of poly and points on a cut plane x = const stay on it."""
    out = []
    for (x, z) in poly:
        cx = min(max(x, xa), xb)
        k = (r - c) / r
        out.append((cx + (x - cx) * k, z * k))
    return out


def write_chamfered_prism_obj(path, poly, inner, y0, y1, c):
    """A prism across y from y0 to y1 over the (x, z) polygon `poly` (as write_prism_obj), its
    side edges chamfered: the full outline between y0 + c and y1 - c, the inset outline `inner`
    (same vertex count) on the two side faces at y0 and y1."""
    n = len(poly)
    rings = [(inner, y0), (poly, y0 + c), (poly, y1 - c), (inner, y1)]
    with open(path, "w") as f:
        f.write("# generated by generate_crawler.py; metres, link frame\n")
        for ring, y in rings:
            for (x, z) in ring:
                f.write("v %.6f %.6f %.6f\n" % (x, y, z))
        for i in range(1, n - 1):  # side face at y0 (faces -y)
            f.write("f %d %d %d\n" % (1, 1 + i, 2 + i))
        last = 3 * n
        for i in range(1, n - 1):  # side face at y1 (faces +y)
            f.write("f %d %d %d\n" % (last + 1, last + 2 + i, last + 1 + i))
        for r in range(3):
            for i in range(n):
                j = (i + 1) % n
                a, b = r * n + 1 + i, r * n + 1 + j
                cc, d = (r + 1) * n + 1 + j, (r + 1) * n + 1 + i
                f.write("f %d %d %d\n" % (a, d, cc))
                f.write("f %d %d %d\n" % (a, cc, b))


def polygon_moments(poly):
    """Area, centroid (x, z) and second moments about the centroid (Sxx = int x^2, Szz) of a
    simple polygon in (x, z)."""
    a = cx = cz = 0.0
    n = len(poly)
    for i in range(n):
        (x0, z0), (x1, z1) = poly[i], poly[(i + 1) % n]
        k = x0 * z1 - x1 * z0
        a += k
        cx += (x0 + x1) * k
        cz += (z0 + z1) * k
    a *= 0.5
    cx /= 6 * a
    cz /= 6 * a
    sxx = szz = 0.0
    for i in range(n):
        (x0, z0), (x1, z1) = poly[i], poly[(i + 1) % n]
        x0, x1, z0, z1 = x0 - cx, x1 - cx, z0 - cz, z1 - cz
        k = x0 * z1 - x1 * z0
        sxx += (x0 * x0 + x0 * x1 + x1 * x1) * k
        szz += (z0 * z0 + z0 * z1 + z1 * z1) * k
    return abs(a), cx, cz, abs(sxx) / 12, abs(szz) / 12


def stadium_inertia(mass, xa, xb, r, width):
    """Inertia about the centroid of a solid stadium prism (axes x, y=width, z), numerically."""
    n = 400
    xs0, xs1 = xa - r, xb + r
    cells = []
    for i in range(n):
        x = xs0 + (i + 0.5) * (xs1 - xs0) / n
        for k in range(n // 2):
            z = -r + (k + 0.5) * 2 * r / (n // 2)
            inside = (xa <= x <= xb and abs(z) <= r) or (x - xa) ** 2 + z * z <= r * r or \
                (x - xb) ** 2 + z * z <= r * r
            if inside:
                cells.append((x, z))
    cx = sum(c[0] for c in cells) / len(cells)
    sxx = sum((c[0] - cx) ** 2 for c in cells) / len(cells)
    szz = sum(c[1] ** 2 for c in cells) / len(cells)
    syy = width * width / 12.0
    ixx = mass * (syy + szz)
    iyy = mass * (sxx + szz)
    izz = mass * (sxx + syy)
    return cx, ixx, iyy, izz


def main():
    os.makedirs(MESH_DIR, exist_ok=True)
    # Main track pieces in the track link frame (origin on the track centre line, axis height).
    h = HALF_AXES
    cuts = [-h - R_P, -h / 3, h / 3, h + R_P]
    names = ["track_rear", "track_mid", "track_front"]
    for name, x0, x1 in zip(names, cuts[:-1], cuts[1:]):
        poly = stadium_polygon(-h, h, R_P, x0, x1)
        write_chamfered_prism_obj(os.path.join(MESH_DIR, name + ".obj"), poly,
                                  inset_polygon(poly, -h, h, R_P, CHAMFER), -TRACK_W / 2,
                                  TRACK_W / 2, CHAMFER)
    # Flipper pieces in the flipper link frame, pointing along +x; rear flippers use the same
    # meshes rotated by pi about z (rpy 0 0 pi), which also mirrors y; see below.
    half = FLIP_L / 2
    for name, x0, x1 in (("flipper_root", -R_P, half), ("flipper_tip", half, FLIP_L + R_P)):
        poly = stadium_polygon(0.0, FLIP_L, R_P, x0, x1)
        write_chamfered_prism_obj(os.path.join(MESH_DIR, name + ".obj"), poly,
                                  inset_polygon(poly, 0.0, FLIP_L, R_P, CHAMFER), -FLIP_W / 2,
                                  FLIP_W / 2, CHAMFER)
    write_prism_obj(os.path.join(MESH_DIR, "chassis.obj"), CHASSIS_PROFILE, -CHASSIS_HALF_Y,
                    CHASSIS_HALF_Y)

    _, t_ixx, t_iyy, t_izz = stadium_inertia(M_TRACK, -h, h, R_P, TRACK_W)
    f_cx, f_ixx, f_iyy, f_izz = stadium_inertia(M_FLIP, 0.0, FLIP_L, R_P, FLIP_W)
    # Chassis inertia from its prism at uniform density (the chamfers' few percent of the
    # belts' volume are left in their stadium inertias).
    area, bcx, bcz, sxx, szz = polygon_moments(CHASSIS_PROFILE)
    by = 2 * CHASSIS_HALF_Y
    b_ixx = M_BASE * (by * by / 12 + szz / area)
    b_iyy = M_BASE * (sxx + szz) / area
    b_izz = M_BASE * (sxx / area + by * by / 12)

    out = []
    w = out.append
    w('<?xml version="1.0"?>')
    w('<!-- Generated by generate_crawler.py: edit that script, not this file. -->')
    w('<robot name="crawler">')
    w('  <link name="base_link">')
    w('    <inertial><origin xyz="%.4f 0 %.4f"/><mass value="%.3f"/>' % (round(bcx, 6) + 0.0, bcz, M_BASE))
    w('      <inertia ixx="%.6f" ixy="0" ixz="0" iyy="%.6f" iyz="0" izz="%.6f"/></inertial>'
      % (b_ixx, b_iyy, b_izz))
    w('    <visual><geometry><mesh filename="package://crawler/meshes/chassis.obj"/></geometry>'
      '</visual>')
    w('    <collision name="chassis"><geometry><mesh filename="meshes/chassis.obj"/></geometry>'
      '</collision>')
    w('  </link>')
    for side, sy in (("left", 1), ("right", -1)):
        w('  <link name="%s_track">' % side)
        w('    <inertial><origin xyz="0 0 0"/><mass value="%.3f"/>' % M_TRACK)
        w('      <inertia ixx="%.6f" ixy="0" ixz="0" iyy="%.6f" iyz="0" izz="%.6f"/></inertial>'
          % (t_ixx, t_iyy, t_izz))
        for name in names:
            w('    <visual><geometry><mesh filename="package://crawler/meshes/%s.obj"/>'
              '</geometry></visual>' % name)
        for name in names:
            w('    <collision name="%s"><geometry><mesh filename="meshes/%s.obj"/></geometry>'
              '</collision>' % (name, name))
        w('  </link>')
        w('  <joint name="%s_track_joint" type="fixed"><parent link="base_link"/>'
          '<child link="%s_track"/><origin xyz="0 %.4f 0"/></joint>' % (side, side, sy * TRACK_Y))
    flippers = [("lf", 1, 1), ("lb", -1, 1), ("rf", 1, -1), ("rb", -1, -1)]
    for name, sx, sy in flippers:
        # The flipper link frame: origin on the joint axis, x along the flipper (for rear
        # flippers the frame is turned by pi about z, so x points backward and y to the right).
        yaw = 0.0 if sx > 0 else math.pi
        # Offset of the belt's centre plane from the joint origin, in the link frame.
        y_off = sy * FLIP_W / 2 * (1 if sx > 0 else -1)
        w('  <link name="flipper_%s">' % name)
        w('    <inertial><origin xyz="%.5f %.4f 0"/><mass value="%.3f"/>' % (f_cx, y_off, M_FLIP))
        w('      <inertia ixx="%.6f" ixy="0" ixz="0" iyy="%.6f" iyz="0" izz="%.6f"/></inertial>'
          % (f_ixx, f_iyy, f_izz))
        for piece in ("flipper_root", "flipper_tip"):
            w('    <visual><origin xyz="0 %.4f 0"/><geometry><mesh filename="package://crawler/'
              'meshes/%s.obj"/></geometry></visual>' % (y_off, piece))
        for piece in ("flipper_root", "flipper_tip"):
            w('    <collision name="%s"><origin xyz="0 %.4f 0"/><geometry><mesh filename='
              '"package://crawler/meshes/%s.obj"/></geometry></collision>' % (piece, y_off, piece))
        w('  </link>')
        # Tip up is positive: front x = +x turns up about -y; the rear frame (yaw pi) has its
        # own x backward, so turning up is again about its -y (= robot +y).
        w('  <joint name="%s_joint" type="revolute"><parent link="base_link"/>'
          '<child link="flipper_%s"/>' % (name, name))
        w('    <origin xyz="%.4f %.4f 0" rpy="0 0 %.6f"/><axis xyz="0 -1 0"/>'
          % (sx * HALF_AXES, sy * FLIP_Y, yaw))
        w('    <limit lower="%.6f" upper="%.6f" effort="%.1f" velocity="%.2f"/></joint>'
          % (-LIMIT, LIMIT, EFFORT, VELOCITY))
    w('  <link name="lidar_link">')
    w('    <visual><origin xyz="0 0 -0.03"/><geometry><cylinder radius="0.04" length="0.06"/>'
      '</geometry></visual>')
    w('    <collision name="lidar"><origin xyz="0 0 -0.03"/><geometry>'
      '<cylinder radius="0.04" length="0.06"/></geometry></collision>')
    w('  </link>')
    w('  <joint name="lidar_joint" type="fixed"><parent link="base_link"/><child link="lidar_link"/>'
      '<origin xyz="0 0 %.4f"/></joint>' % LIDAR_Z)
    w('  <link name="imu_link"/>')
    w('  <joint name="imu_joint" type="fixed"><parent link="base_link"/><child link="imu_link"/>'
      '<origin xyz="0 0 0"/></joint>')
    w('</robot>')
    with open(os.path.join(HERE, "crawler.urdf"), "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
