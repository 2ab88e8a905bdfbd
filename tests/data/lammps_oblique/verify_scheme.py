#!/usr/bin/env python3
"""Independent re-implementation (python3 stdlib) of what LAMMPS does in in.oblique:
fix rigid/small (velocity Verlet with Richardson quaternion update, half-step velocities seen by
the contact forces) + pair gran/hooke/history with body masses in m_eff.  Starts from data.oblique
(rebuilding mass, COM, V, L from the atoms as fix rigid/small does), works in the clump-file body
frame, and compares with reference.txt.  Prints the max deviations.   usage: verify_scheme.py
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
KN, KT, GN, GT, MU = 2e5, 1e5, 33.5, 16.75, 0.5
DT, NRUN, NSPH = 1e-4, 4000, 69


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def rotmat(q):
    w, x, y, z = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def mv(R, v):
    return [R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2],
            R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2],
            R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2]]


def vecquat(a, b):      # (0,a) * b
    return [-a[0] * b[1] - a[1] * b[2] - a[2] * b[3],
            b[0] * a[0] + a[1] * b[3] - a[2] * b[2],
            b[0] * a[1] + a[2] * b[1] - a[0] * b[3],
            b[0] * a[2] + a[0] * b[2] - a[1] * b[1]]


def qnormalize(q):
    n = 1.0 / math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    return [c * n for c in q]


def richardson(q, w, L, I, dtq):
    wq = vecquat(w, q)
    qfull = qnormalize([q[k] + dtq * wq[k] for k in range(4)])
    qhalf = qnormalize([q[k] + 0.5 * dtq * wq[k] for k in range(4)])
    w = [c / I for c in L]                    # mq_to_omega(L, qhalf) for isotropic inertia
    wq = vecquat(w, qhalf)
    qhalf = qnormalize([qhalf[k] + 0.5 * dtq * wq[k] for k in range(4)])
    return qnormalize([2.0 * qhalf[k] - qfull[k] for k in range(4)]), w


def main():
    sph = [tuple(map(float, l.split())) for l in open(os.path.join(HERE, 'superball_s3.txt')) if not l.startswith('#')]
    init = {}
    for l in open(os.path.join(HERE, 'initial.txt')):
        if not l.startswith('#'):
            t = l.split()
            init[int(t[0])] = list(map(float, t[1:]))
    # atoms from the data file
    lines = open(os.path.join(HERE, 'data.oblique')).read().split('\n')
    ia, iv = lines.index('Atoms # sphere'), lines.index('Velocities')
    atoms = [list(map(float, l.split())) for l in lines[ia + 2:iv - 1]]
    vels = [list(map(float, l.split())) for l in lines[iv + 2:iv + 2 + len(atoms)]]
    bodies = []
    for b in (1, 2):
        A = atoms[(b - 1) * NSPH:b * NSPH]
        Vv = vels[(b - 1) * NSPH:b * NSPH]
        m = [4.0 * math.pi / 3.0 * (0.5 * a[2]) ** 3 * a[3] for a in A]
        M = sum(m)
        X = [sum(m[i] * A[i][4 + k] for i in range(NSPH)) / M for k in range(3)]
        V = [sum(m[i] * Vv[i][1 + k] for i in range(NSPH)) / M for k in range(3)]
        L = [0.0, 0.0, 0.0]
        It = 0.0
        for i in range(NSPH):
            r = [A[i][4 + k] - X[k] for k in range(3)]
            rv = cross(r, Vv[i][1:4])
            rad = 0.5 * A[i][2]
            for k in range(3):
                L[k] += m[i] * rv[k] + 0.4 * m[i] * rad * rad * Vv[i][4 + k]
            It += m[i] * (2.0 / 3.0) * (r[0] ** 2 + r[1] ** 2 + r[2] ** 2) + 0.4 * m[i] * rad * rad
        q = init[b][3:7]
        bodies.append(dict(M=M, I=It, X=X, V=V, L=L, q=q, w=[c / It for c in L], F=[0.0] * 3, T=[0.0] * 3))
    rad = [s[3] for s in sph]
    shear = {}

    def place(B):
        R = rotmat(B['q'])
        xs, vs = [], []
        for s in sph:
            d = mv(R, s[:3])
            xs.append([B['X'][k] + d[k] for k in range(3)])
            wd = cross(B['w'], d)
            vs.append([B['V'][k] + wd[k] for k in range(3)])
        B['xs'], B['vs'] = xs, vs

    def forces():
        A, B = bodies
        fA = [[0.0] * 3 for _ in range(NSPH)]
        fB = [[0.0] * 3 for _ in range(NSPH)]
        tA = [0.0] * 3
        tB = [0.0] * 3
        meff = A['M'] * B['M'] / (A['M'] + B['M'])
        dXc = [A['X'][k] - B['X'][k] for k in range(3)]
        if dXc[0] ** 2 + dXc[1] ** 2 + dXc[2] ** 2 < 3.2 ** 2:
            for i in range(NSPH):
                xi = A['xs'][i]
                for j in range(NSPH):
                    xj = B['xs'][j]
                    delx, dely, delz = xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]
                    rsq = delx * delx + dely * dely + delz * delz
                    radsum = rad[i] + rad[j]
                    if rsq >= radsum * radsum:
                        shear.pop((i, j), None)
                        continue
                    r = math.sqrt(rsq)
                    rinv, rsqinv = 1.0 / r, 1.0 / rsq
                    vi, vj = A['vs'][i], B['vs'][j]
                    vr = [vi[k] - vj[k] for k in range(3)]
                    vnnr = vr[0] * delx + vr[1] * dely + vr[2] * delz
                    vn = [delx * vnnr * rsqinv, dely * vnnr * rsqinv, delz * vnnr * rsqinv]
                    vt = [vr[k] - vn[k] for k in range(3)]
                    wr = [(rad[i] * A['w'][k] + rad[j] * B['w'][k]) * rinv for k in range(3)]
                    ccel = KN * (radsum - r) * rinv - meff * GN * vnnr * rsqinv
                    vtr = [vt[0] - (delz * wr[1] - dely * wr[2]),
                           vt[1] - (delx * wr[2] - delz * wr[0]),
                           vt[2] - (dely * wr[0] - delx * wr[1])]
                    sh = shear.get((i, j), [0.0, 0.0, 0.0])
                    sh = [sh[k] + vtr[k] * DT for k in range(3)]
                    shrmag = math.sqrt(sh[0] ** 2 + sh[1] ** 2 + sh[2] ** 2)
                    rsht = (sh[0] * delx + sh[1] * dely + sh[2] * delz) * rsqinv
                    sh = [sh[0] - rsht * delx, sh[1] - rsht * dely, sh[2] - rsht * delz]
                    fs = [-(KT * sh[k] + meff * GT * vtr[k]) for k in range(3)]
                    fsm = math.sqrt(fs[0] ** 2 + fs[1] ** 2 + fs[2] ** 2)
                    fn = MU * abs(ccel * r)
                    if fsm > fn:
                        if shrmag != 0.0:
                            sh = [(fn / fsm) * (sh[k] + meff * GT * vtr[k] / KT) - meff * GT * vtr[k] / KT for k in range(3)]
                            fs = [c * fn / fsm for c in fs]
                        else:
                            fs = [0.0, 0.0, 0.0]
                    shear[(i, j)] = sh
                    f = [delx * ccel + fs[0], dely * ccel + fs[1], delz * ccel + fs[2]]
                    tor = [rinv * (dely * fs[2] - delz * fs[1]), rinv * (delz * fs[0] - delx * fs[2]),
                           rinv * (delx * fs[1] - dely * fs[0])]
                    for k in range(3):
                        fA[i][k] += f[k]
                        fB[j][k] -= f[k]
                        tA[k] -= rad[i] * tor[k]
                        tB[k] -= rad[j] * tor[k]
        for Bd, fl, tl in ((A, fA, tA), (B, fB, tB)):
            F = [0.0] * 3
            T = list(tl)       # LAMMPS adds the atom torques after the r x f sum; order differs only by rounding
            rf = [0.0] * 3
            for i in range(NSPH):
                d = [Bd['xs'][i][k] - Bd['X'][k] for k in range(3)]
                c = cross(d, fl[i])
                for k in range(3):
                    F[k] += fl[i][k]
                    rf[k] += c[k]
            Bd['F'] = F
            Bd['T'] = [rf[k] + tl[k] for k in range(3)]

    for B in bodies:
        place(B)
    out = {0: [dict(X=list(B['X']), q=list(B['q']), V=list(B['V']), L=list(B['L']), xs=[list(x) for x in B['xs']]) for B in bodies]}
    dtf = 0.5 * DT
    for step in range(1, NRUN + 1):
        for B in bodies:
            for k in range(3):
                B['V'][k] += dtf / B['M'] * B['F'][k]
                B['X'][k] += DT * B['V'][k]
                B['L'][k] += dtf * B['T'][k]
            B['w'] = [c / B['I'] for c in B['L']]
            B['q'], B['w'] = richardson(B['q'], B['w'], B['L'], B['I'], 0.5 * DT)
            place(B)
        forces()
        for B in bodies:
            for k in range(3):
                B['V'][k] += dtf / B['M'] * B['F'][k]
                B['L'][k] += dtf * B['T'][k]
            B['w'] = [c / B['I'] for c in B['L']]
            # set_v: atom velocities with the full-step omega (not used again before the next initial step)
        if step % 20 == 0:
            for B in bodies:
                place(B)
            out[step] = [dict(X=list(B['X']), q=list(B['q']), V=list(B['V']), L=list(B['L']), xs=[list(x) for x in B['xs']]) for B in bodies]
    # compare with reference.txt
    emax = {'x': (0, 0), 'v': (0, 0), 'L': (0, 0), 'q': (0, 0), 'sph': (0, 0)}
    for l in open(os.path.join(HERE, 'reference.txt')):
        if l.startswith('#'):
            continue
        t = l.split()
        s, b = int(t[0]), int(t[1])
        v = list(map(float, t[2:18]))
        o = out[s][b - 1]
        q = o['q'] if o['q'][0] >= 0 else [-c for c in o['q']]
        errs = {'x': max(abs(o['X'][k] - v[k]) for k in range(3)),
                'q': max(abs(q[k] - v[3 + k]) for k in range(4)),
                'v': max(abs(o['V'][k] - v[7 + k]) for k in range(3)),
                'L': max(abs(o['L'][k] - v[10 + k]) for k in range(3))}
        es = 0.0
        for m in range(3):
            idx = int(t[23 + 4 * m])
            xs = list(map(float, t[24 + 4 * m:27 + 4 * m]))
            es = max(es, max(abs(o['xs'][idx][k] - xs[k]) for k in range(3)))
        errs['sph'] = es
        for k, e in errs.items():
            if e > emax[k][0]:
                emax[k] = (e, s)
    print('python re-implementation vs reference.txt, max abs deviation (step):')
    for k, (e, s) in emax.items():
        print('  %-4s %.3e  (step %d)' % (k, e, s))


if __name__ == '__main__':
    main()
