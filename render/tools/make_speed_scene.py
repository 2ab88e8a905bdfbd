#!/usr/bin/env python3
"""The speed scene of render/README.md: 1000 s = 6 bodies (229 spheres each) in a dense packing.

Replicates the 216-body equilibrated state bodies_s6.eq.txt 2 x 2 x 2 times (1728 bodies in a box
twice as wide) and keeps the 1000 bodies nearest the box's lower corner (max-norm distance, ties
by id): a cube-shaped block of real packing, not a random placement. Stdlib only, deterministic.

    python3 render/tools/make_speed_scene.py ../shared/anchors/lammps/states/bodies_s6.eq.txt speed_1000.txt
"""
import sys


def main(src, dst, keep=1000):
    header, bodies, box = [], [], None
    for line in open(src):
        if line.startswith('#'):
            if 'box xlo xhi ylo yhi zlo zhi =' in line:
                box = [float(v) for v in line.split('=')[1].split()]
            continue
        if line.strip():
            bodies.append(line.split())
    lo = [box[0], box[2], box[4]]
    length = [box[1] - box[0], box[3] - box[2], box[5] - box[4]]
    copies = []
    for i in range(2):
        for j in range(2):
            for k in range(2):
                for b in bodies:
                    x = [float(b[1]) + i * length[0], float(b[2]) + j * length[1], float(b[3]) + k * length[2]]
                    d = max(x[a] - lo[a] for a in range(3))
                    copies.append((d, len(copies), x, b[4:]))
    copies.sort()
    with open(dst, 'w') as out:
        out.write('# speed scene: %d bodies from %s replicated 2x2x2, nearest the lower corner\n' % (keep, src))
        out.write('# box xlo xhi ylo yhi zlo zhi = %r %r %r %r %r %r\n' % (
            lo[0], lo[0] + 2 * length[0], lo[1], lo[1] + 2 * length[1], lo[2], lo[2] + 2 * length[2]))
        for n, (_, _, x, rest) in enumerate(copies[:keep]):
            out.write(' '.join([str(n + 1)] + [repr(v) for v in x] + rest) + '\n')


if __name__ == '__main__':
    main(sys.argv[1], sys.argv[2])
