#!/usr/bin/env python3
"""Write the LAMMPS data file data.oblique and initial.txt (body states) for the
two-clump oblique collision with friction.  python3 stdlib only, deterministic.

Bodies: two s=3 superball clumps (69 spheres each) from
  <anchors>/lammps/clumps/superball_s3.txt   (body frame x y z r, COM at 0)
copied here as superball_s3.txt so the directory is self-contained.
Atoms: diameter 2r, density = the clump header's per-sphere density, so the atom
masses sum to the body mass; atom velocity v = V + w x (R(q) d), atom omega = w
(fix rigid/small then rebuilds exactly L = I w, V from the atoms).

usage: make_data.py        (writes data.oblique, initial.txt)
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
CLUMP = os.path.join(HERE, 'superball_s3.txt')
BOX = (-30.0, 30.0)          # cube [-30,30]^3, periodic, bodies near the centre


def quat_axis_angle(ax, th_deg):
    n = math.sqrt(sum(c * c for c in ax))
    th = math.radians(th_deg)
    s = math.sin(th / 2) / n
    q = (math.cos(th / 2), ax[0] * s, ax[1] * s, ax[2] * s)
    return q if q[0] >= 0 else tuple(-c for c in q)


# ---- the scene: id, COM, quaternion (body->space, clump-file frame), V, omega (space frame)
# Body A: generic orientation qA, moving at V_A with a spin.  Body B: almost the same
# orientation (qB = qA * small extra rotation) so that a face of A meets a face of B
# nearly flat (several simultaneous sphere contacts), placed at R(qA) * OFFSET_B
# (an oblique, off-centre impact), moving slowly.
ANG_A, AXIS_A = 20.0, (0.3, -0.5, 0.8)
ANG_B, AXIS_B = 6.0, (-0.6, 0.2, 0.45)
OFFSET_B = (2.10, 0.6, 0.3)
V_A, W_A = (4.0, 0.6, 0.0), (0.3, -0.4, 0.8)
V_B, W_B = (-0.05, 0.0, 0.02), (0.0, 0.4, -0.3)


def qmul(a, b):
    return (a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0])


def scene():
    qa = quat_axis_angle(AXIS_A, ANG_A)
    qb = qmul(qa, quat_axis_angle(AXIS_B, ANG_B))
    qb = tuple(c / math.sqrt(sum(t * t for t in qb)) for c in qb)
    xb = tuple(round(c, 6) for c in mv(rotmat(qa), OFFSET_B))
    return [(1, (0.0, 0.0, 0.0), qa, V_A, W_A),
            (2, xb, qb, V_B, W_B)]


def read_clump(path):
    sph, dens, mass = [], None, None
    for line in open(path):
        if line.startswith('#'):
            if 'per-sphere density' in line:
                dens = float(line.split('per-sphere density')[1].split(',')[0])
                mass = float(line.split('body mass = sum m_i =')[1])
            continue
        sph.append(tuple(map(float, line.split())))
    return sph, dens, mass


def rotmat(q):
    w, x, y, z = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def mv(R, v):
    return [sum(R[i][k] * v[k] for k in range(3)) for i in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def sphere_world(body, sph):
    _, X, q, V, w = body
    R = rotmat(q)
    out = []
    for (dx, dy, dz, r) in sph:
        d = mv(R, (dx, dy, dz))
        x = [X[k] + d[k] for k in range(3)]
        wxd = cross(w, d)
        v = [V[k] + wxd[k] for k in range(3)]
        out.append((x, v, r))
    return out


def min_gap(a, b):
    g = 1e9
    for (xa, _, ra) in a:
        for (xb, _, rb) in b:
            g = min(g, math.dist(xa, xb) - ra - rb)
    return g


def main():
    sph, dens, mass = read_clump(CLUMP)
    BODIES = scene()
    worlds = [sphere_world(b, sph) for b in BODIES]
    gap = min_gap(worlds[0], worlds[1])
    natoms = len(sph) * len(BODIES)
    with open(os.path.join(HERE, 'data.oblique'), 'w') as f:
        f.write('LAMMPS data: two s=3 clumps (69 spheres each), oblique collision; written by make_data.py\n\n')
        f.write('%d atoms\n1 atom types\n\n' % natoms)
        for d in 'xyz':
            f.write('%r %r %slo %shi\n' % (BOX[0], BOX[1], d, d))
        f.write('\nAtoms # sphere\n\n')
        n = 0
        for b, wld in zip(BODIES, worlds):
            for (x, v, r) in wld:
                n += 1
                # id type diameter density x y z  (molecule id via the Molecules section)
                f.write('%d 1 %r %r %r %r %r\n' % (n, 2.0 * r, dens, x[0], x[1], x[2]))
        f.write('\nVelocities\n\n')
        n = 0
        for b, wld in zip(BODIES, worlds):
            for (x, v, r) in wld:
                n += 1
                f.write('%d %r %r %r %r %r %r\n' % (n, v[0], v[1], v[2], b[4][0], b[4][1], b[4][2]))
        f.write('\nMolecules\n\n')
        n = 0
        for b in BODIES:
            for _ in sph:
                n += 1
                f.write('%d %d\n' % (n, b[0]))
    with open(os.path.join(HERE, 'initial.txt'), 'w') as f:
        f.write('# initial body states of the two-clump oblique collision (tests/data/lammps_oblique), written by make_data.py\n')
        f.write('# shape file superball_s3.txt (69 spheres, body frame x y z r, COM at 0); body mass %.10g (header)\n' % mass)
        f.write('# box [%g,%g]^3 periodic (bodies far from the boundaries); no gravity\n' % BOX)
        f.write('# convention: x_sphere = x + R(q) d_body, q = (qw,qx,qy,qz) unit body->space, qw >= 0; w = space-frame angular velocity\n')
        f.write('# atom i of body b in data.oblique is sphere (i-1) mod 69 of the shape file (ids 1-69 body 1, 70-138 body 2)\n')
        f.write('# min sphere-sphere gap between the bodies at t=0: %.6f\n' % gap)
        f.write('# columns: id x y z qw qx qy qz vx vy vz wx wy wz\n')
        for (i, X, q, V, w) in BODIES:
            f.write('%d %s\n' % (i, ' '.join(repr(float(t)) for t in list(X) + list(q) + list(V) + list(w))))
    print('wrote data.oblique (%d atoms) and initial.txt; min gap at t=0 = %.6f' % (natoms, gap))


if __name__ == '__main__':
    main()
