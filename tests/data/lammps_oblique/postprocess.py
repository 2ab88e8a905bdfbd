#!/usr/bin/env python3
"""Turn the raw LAMMPS dumps of in.oblique (lmp_*.dump, lmp_ncont.dat, log.oblique) into the
reference files of tests/data/lammps_oblique:

  reference.txt   body states every 20 steps (+ 3 sphere positions per body, contact count)
  contacts.txt    number of sphere-sphere contacts every step, and one line per contact
  atoms_step0.txt / atoms_end.txt   all 138 atom positions (and velocities) at step 0 / the last step

and check: the body frame LAMMPS picked vs the clump-file frame (initial.txt), sphere positions
rebuilt from the body states, momentum, energies.  python3 stdlib only.
"""
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SEL = (28, 25, 22)       # clump-file sphere indices (0-based) dumped every output step
NSPH = 69
MU = 0.5


def P(name):
    return os.path.join(HERE, name)


# ---------------------------------------------------------------- small linear algebra
def rotmat(q):
    w, x, y, z = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def mv(R, v):
    return [sum(R[i][k] * v[k] for k in range(3)) for i in range(3)]


def mtv(R, v):
    return [sum(R[k][i] * v[k] for k in range(3)) for i in range(3)]


def qmul(a, b):
    return (a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0])


def qconj(q):
    return (q[0], -q[1], -q[2], -q[3])


def qnorm(q):
    n = math.sqrt(sum(c * c for c in q))
    q = tuple(c / n for c in q)
    return q if q[0] >= 0 else tuple(-c for c in q)


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


# ---------------------------------------------------------------- readers
def read_clump(path):
    sph = []
    for line in open(path):
        if not line.startswith('#'):
            sph.append(tuple(map(float, line.split())))
    return sph


def read_initial(path):
    b = {}
    for line in open(path):
        if line.startswith('#') or not line.strip():
            continue
        t = line.split()
        v = list(map(float, t[1:]))
        b[int(t[0])] = dict(x=v[0:3], q=tuple(v[3:7]), v=v[7:10], w=v[10:13])
    return b


def read_dump(path):
    """LAMMPS dump (custom or local): list of (step, column names, rows)"""
    frames = []
    with open(path) as f:
        lines = f.read().split('\n')
    i = 0
    while i < len(lines):
        if lines[i].startswith('ITEM: TIMESTEP'):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            j = i + 4
            while not (lines[j].startswith('ITEM: ATOMS') or lines[j].startswith('ITEM: ENTRIES')):
                j += 1
            cols = lines[j].split()[2:]
            rows = [lines[j + 1 + k].split() for k in range(n)]
            frames.append((step, cols, rows))
            i = j + 1 + n
        else:
            i += 1
    return frames


# rigid/local columns of in.oblique, in order
RL = ['id', 'mol', 'mass', 'xu', 'yu', 'zu', 'vx', 'vy', 'vz', 'quatw', 'quati', 'quatj', 'quatk',
      'angmomx', 'angmomy', 'angmomz', 'omegax', 'omegay', 'omegaz', 'inertiax', 'inertiay', 'inertiaz',
      'fx', 'fy', 'fz', 'tqx', 'tqy', 'tqz']


def bodies_by_step(frames):
    out = {}
    for step, cols, rows in frames:
        d = {}
        for r in rows:
            rec = dict(zip(RL, map(float, r)))
            d[int(rec['mol'])] = rec
        out[step] = d
    return out


def main():
    sph = read_clump(P('superball_s3.txt'))
    init = read_initial(P('initial.txt'))
    bod = bodies_by_step(read_dump(P('lmp_bodies.dump')))
    sel = {s: {int(r[0]): list(map(float, r[2:5])) for r in rows} for s, c, rows in read_dump(P('lmp_sel.dump'))}
    atoms = {s: rows for s, c, rows in read_dump(P('lmp_atoms.dump'))}
    steps = sorted(bod)
    s0, s1 = steps[0], steps[-1]
    ncont = {}
    for line in open(P('lmp_ncont.dat')):
        if not line.startswith('#'):
            t = line.split()
            ncont[int(t[0])] = int(round(float(t[1])))
    pairs = [(s, rows) for s, c, rows in read_dump(P('lmp_pairs.dump')) if rows]
    ids = sorted(init)
    mass = {b: bod[s0][b]['mass'] for b in ids}
    inert = {b: [bod[s0][b]['inertia' + c] for c in 'xyz'] for b in ids}

    # ---- body-frame relation: R(q_lmp) = R(q_file) R(c)  <=>  q_lmp = q_file * c  (c constant per body)
    cq = {}
    for b in ids:
        ql = (bod[s0][b]['quatw'], bod[s0][b]['quati'], bod[s0][b]['quatj'], bod[s0][b]['quatk'])
        cq[b] = qnorm(qmul(qconj(init[b]['q']), ql))

    def q_file(b, rec):
        ql = (rec['quatw'], rec['quati'], rec['quatj'], rec['quatk'])
        return qnorm(qmul(ql, qconj(cq[b]))), ql

    # drift of c over time (recomputed from the sphere positions would be the frame-free check; here
    # check that the converted quaternion rebuilds the dumped sphere positions)
    def rebuild_err(step, which):
        err = 0.0
        for b in ids:
            rec = bod[step][b]
            q, _ = q_file(b, rec)
            R = rotmat(q)
            X = [rec['xu'], rec['yu'], rec['zu']]
            for k in which:
                aid = (b - 1) * NSPH + k + 1
                xa = sel[step][aid] if which is SEL else None
                d = mv(R, sph[k][:3])
                xr = [X[m] + d[m] for m in range(3)]
                err = max(err, max(abs(xr[m] - xa[m]) for m in range(3)))
        return err

    sel_err = max(rebuild_err(s, SEL) for s in steps)

    def all_atoms_err(step):
        rows = atoms[step]
        e_file = e_lmp = 0.0
        for r in rows:
            aid, mol = int(r[0]), int(r[1])
            k = (aid - 1) % NSPH
            rec = bod[step][mol]
            X = [rec['xu'], rec['yu'], rec['zu']]
            q, ql = q_file(mol, rec)
            xa = list(map(float, r[2:5]))
            d = mv(rotmat(q), sph[k][:3])
            e_file = max(e_file, max(abs(X[m] + d[m] - xa[m]) for m in range(3)))
            dl = mtv(rotmat(cq[mol]), sph[k][:3])      # LAMMPS's body-frame offset R(c)^T d
            d2 = mv(rotmat(ql), dl)
            e_lmp = max(e_lmp, max(abs(X[m] + d2[m] - xa[m]) for m in range(3)))
        return e_file, e_lmp

    e0 = all_atoms_err(s0)
    e1 = all_atoms_err(s1)
    # initial.txt itself against the step-0 atoms (no LAMMPS quaternion involved)
    e_init = 0.0
    for r in atoms[s0]:
        aid, mol = int(r[0]), int(r[1])
        k = (aid - 1) % NSPH
        d = mv(rotmat(init[mol]['q']), sph[k][:3])
        e_init = max(e_init, max(abs(init[mol]['x'][m] + d[m] - float(r[2 + m])) for m in range(3)))
    # initial body velocities vs LAMMPS step 0
    dv0 = max(abs(bod[s0][b][c] - init[b]['v'][m]) for b in ids for m, c in enumerate(('vx', 'vy', 'vz')))
    dw0 = max(abs(bod[s0][b][c] - init[b]['w'][m]) for b in ids for m, c in enumerate(('omegax', 'omegay', 'omegaz')))
    # omega vs L/I (isotropic inertia): max relative difference
    dwl = 0.0
    for s in steps:
        for b in ids:
            rec = bod[s][b]
            w = [rec['omega' + c] for c in 'xyz']
            dw = [w[m] - rec['angmom' + c] / inert[b][m] for m, c in enumerate('xyz')]
            dwl = max(dwl, math.sqrt(dot(dw, dw) / dot(w, w)))

    # ---- conservation and energies
    def totals(s):
        Pm = [0.0] * 3
        Lt = [0.0] * 3
        kt = kr = 0.0
        for b in ids:
            r = bod[s][b]
            v = [r['vx'], r['vy'], r['vz']]
            X = [r['xu'], r['yu'], r['zu']]
            L = [r['angmomx'], r['angmomy'], r['angmomz']]
            w = [r['omegax'], r['omegay'], r['omegaz']]
            for m in range(3):
                Pm[m] += mass[b] * v[m]
            xv = cross(X, v)
            for m in range(3):
                Lt[m] += mass[b] * xv[m] + L[m]
            kt += 0.5 * mass[b] * dot(v, v)
            kr += 0.5 * dot(L, w)
        return Pm, Lt, kt, kr

    P0, L0, kt0, kr0 = totals(s0)
    P1, L1, kt1, kr1 = totals(s1)
    dP = max(max(abs(totals(s)[0][m] - P0[m]) for m in range(3)) for s in steps)
    pmag = math.sqrt(dot(P0, P0))

    # ---- contacts
    nmax = max(ncont.values())
    on = [s for s in sorted(ncont) if ncont[s] > 0]
    contact_lines = []
    nslide = 0
    ftmax = 0.0
    for s, rows in pairs:
        for r in rows:
            a1, a2 = int(float(r[0])), int(float(r[1]))
            dist, fnsig, ft = float(r[2]), float(r[3]), float(r[4])
            fn = abs(fnsig)
            ratio = ft / (MU * fn) if fn > 0 else 0.0
            if ratio > 0.99:
                nslide += 1
            ftmax = max(ftmax, ft)
            b1, b2 = (a1 - 1) // NSPH + 1, (a2 - 1) // NSPH + 1
            contact_lines.append('%d %d %d %d %d %.17g %.17g %.17g %.6f' % (
                s, a1, a2, (a1 - 1) % NSPH, (a2 - 1) % NSPH, dist, fn, ft, ratio))
    # pairs per step from the pair dump must equal the contact/atom count
    npd = {}
    for s, rows in pairs:
        npd[s] = len(rows)
    mism = sum(1 for s in ncont if npd.get(s, 0) != ncont[s])

    # ---- LAMMPS version and command
    try:
        ver = subprocess.run(['lmp', '-h'], capture_output=True, text=True, input='').stdout
        ver = [l for l in ver.split('\n') if 'Large-scale' in l][0].split(' - ', 1)[1].strip()
    except Exception:
        ver = open(P('log.oblique')).readline().strip()

    deck = open(P('in.oblique')).read().rstrip('\n').split('\n')
    summary = []
    summary.append('LAMMPS version: %s (Debian package lammps, serial run, 1 MPI rank)' % ver)
    summary.append('command: python3 make_data.py && lmp -in in.oblique -log log.oblique && python3 postprocess.py   (= ./run.sh)')
    summary.append('scene: two s=3 superball clumps (superball_s3.txt, 69 spheres), oblique off-centre impact with friction mu = %g; initial states initial.txt' % MU)
    for b in ids:
        summary.append('body %d: mass used by LAMMPS (sum of atom masses) %.17g; principal inertia (inertiax/y/z) %.17g %.17g %.17g'
                       % (b, mass[b], *inert[b]))
    summary.append('body frame: LAMMPS diagonalises the (isotropic) inertia tensor of the atoms and picks its own principal axes,')
    summary.append('  so its quaternion q_lmp = q_file * c with a constant unit quaternion c per body (R(q_lmp) = R(q_file) R(c),')
    summary.append('  LAMMPS body-frame offsets d_lmp = R(c)^T d_file).  The qw..qz columns below are q_file = q_lmp * conj(c) (clump-file')
    summary.append('  frame, the convention of initial.txt: x_sphere = x + R(q) d_file); the raw LAMMPS quaternion is in lqw..lqz.')
    for b in ids:
        c = cq[b]
        ang = 2 * math.degrees(math.acos(min(1.0, abs(c[0]))))
        summary.append('  c(body %d) = %.17g %.17g %.17g %.17g  (rotation by %.6f deg)' % (b, c[0], c[1], c[2], c[3], ang))
    for b in ids:
        ql0 = (bod[s0][b]['quatw'], bod[s0][b]['quati'], bod[s0][b]['quatj'], bod[s0][b]['quatk'])
        R0 = rotmat(ql0)
        perm = max(min(abs(abs(R0[i][j]) - 1), abs(R0[i][j])) for i in range(3) for j in range(3))
        summary.append('  LAMMPS q at step 0, body %d: %.17g %.17g %.17g %.17g; R(q_lmp(0)) is a signed permutation matrix to %.1e'
                       % (b, *ql0, perm))
    summary.append('  i.e. at step 0 LAMMPS\'s body axes are the lab axes (up to order/sign): the space-frame inertia tensor is isotropic to')
    summary.append('  rounding, Jacobi makes no rotation and only its eigenvalue sort permutes the axes.  Which permutation depends on')
    summary.append('  rounding noise (here Rx(90 deg) for body 1, identity for body 2): do not rely on it, use c or the sphere positions.')
    summary.append('checks (max abs coordinate error):')
    summary.append('  initial.txt + R(q) d_file vs LAMMPS atoms at step %d: %.2e' % (s0, e_init))
    summary.append('  reference x + R(q_file) d_file vs LAMMPS atoms, all 138: step %d %.2e, step %d %.2e' % (s0, e0[0], s1, e1[0]))
    summary.append('  reference x + R(q_lmp) R(c)^T d_file vs LAMMPS atoms:     step %d %.2e, step %d %.2e' % (s0, e0[1], s1, e1[1]))
    summary.append('  reference x + R(q_file) d_file vs the dumped spheres %s of each body, all output steps: %.2e' % (list(SEL), sel_err))
    summary.append('  LAMMPS step-0 body V, omega vs initial.txt: max |dV| %.2e, max |dw| %.2e' % (dv0, dw0))
    summary.append('  omega = L / I (isotropic inertia) at all output steps: max |w - L/I|/|w| %.2e' % dwl)
    summary.append('conservation: total momentum P(0) = %.15g %.15g %.15g, max |P(t)-P(0)| over output steps %.2e (|P| = %.6g)'
                   % (P0[0], P0[1], P0[2], dP, pmag))
    summary.append('  total angular momentum about the origin (sum m x x v + L): start %.12g %.12g %.12g, end %.12g %.12g %.12g'
                   % (L0[0], L0[1], L0[2], L1[0], L1[1], L1[2]))
    summary.append('  (not exactly conserved by gran/hooke/history: the tangential force acts at the sphere centres with lever arm r_i,')
    summary.append('   the pair torque sum misses delta * n x F_t per contact, delta = overlap)')
    summary.append('kinetic energy: start trans %.12g rot %.12g total %.12g; end trans %.12g rot %.12g total %.12g'
                   % (kt0, kr0, kt0 + kr0, kt1, kr1, kt1 + kr1))
    for b in ids:
        La = [bod[s0][b]['angmom' + c] for c in 'xyz']
        Lb = [bod[s1][b]['angmom' + c] for c in 'xyz']
        summary.append('  body %d spin L: start %.6g %.6g %.6g -> end %.6g %.6g %.6g' % (b, *La, *Lb))
    summary.append('contacts: sphere-sphere contacts between the bodies during steps %d..%d (%d steps with >= 1 contact), max %d simultaneous;'
                   % (on[0], on[-1], len(on), nmax))
    summary.append('  %d contact-steps, %d of them at the Coulomb limit (|F_t| >= 0.99 mu F_n: sliding), the others sticking; max |F_t| %.6g; count mismatches pair/local vs contact/atom: %d'
                   % (len(contact_lines), nslide, ftmax, mism))

    with open(P('reference.txt'), 'w') as f:
        f.write('# LAMMPS reference: two-clump oblique collision with friction (tests/data/lammps_oblique)\n')
        for line in summary:
            f.write('# ' + line + '\n')
        f.write('# output: every 20 steps (dt = 1e-4), after the step (full-step velocities); one line per body\n')
        f.write('# columns: step id x y z qw qx qy qz vx vy vz Lx Ly Lz wx wy wz ncont lqw lqx lqy lqz'
                ' s1 s1x s1y s1z s2 s2x s2y s2z s3 s3x s3y s3z\n')
        f.write('#   x = COM (unwrapped), q = body->space in the clump-file frame (qw >= 0), v = COM velocity,'
                ' L = space-frame angular momentum about the COM, w = space-frame angular velocity,\n')
        f.write('#   ncont = sphere-sphere contacts between the bodies at that step, lq = LAMMPS quaternion (its own body frame),\n')
        f.write('#   s1..s3 = clump-file sphere index (0-based) and its LAMMPS atom position (frame-independent check)\n')
        f.write('# deck (in.oblique):\n')
        for line in deck:
            f.write('#   | ' + line + '\n')
        for s in steps:
            for b in ids:
                r = bod[s][b]
                q, ql = q_file(b, r)
                vals = [r['xu'], r['yu'], r['zu'], *q, r['vx'], r['vy'], r['vz'],
                        r['angmomx'], r['angmomy'], r['angmomz'], r['omegax'], r['omegay'], r['omegaz']]
                line = '%d %d %s %d %s' % (s, b, ' '.join('%.17g' % v for v in vals), ncont.get(s, 0),
                                           ' '.join('%.17g' % v for v in ql))
                for k in SEL:
                    x = sel[s][(b - 1) * NSPH + k + 1]
                    line += ' %d %.17g %.17g %.17g' % (k, *x)
                f.write(line + '\n')

    with open(P('contacts.txt'), 'w') as f:
        f.write('# sphere-sphere contacts between the two bodies (LAMMPS compute contact/atom, reduced; intra-body pairs excluded)\n')
        f.write('# %s\n' % summary[-2])
        f.write('# %s\n' % summary[-1])
        f.write('# section 1: every step with >= 1 contact (all other steps of 0..%d have 0): step ncontacts\n' % s1)
        f.write('# section 2 (lines starting with "C"): one line per contact and step, from compute pair/local ... cutoff radius\n')
        f.write('#   C step atom_i atom_j sphere_i sphere_j dist F_n |F_t| |F_t|/(mu F_n)\n')
        f.write('#   F_n = |kn (ri+rj-dist) - meff gn v_n| (pair/local force), |F_t| after the Coulomb cap; both from the pair\n')
        f.write('#   style single() at the end of the step (full-step velocities, current shear), i.e. a diagnostic, not the applied force\n')
        for s in on:
            f.write('%d %d\n' % (s, ncont[s]))
        for line in contact_lines:
            f.write('C ' + line + '\n')

    for name, s in (('atoms_step0.txt', s0), ('atoms_end.txt', s1)):
        with open(P(name), 'w') as f:
            f.write('# LAMMPS atom positions at step %d (t = %g) of in.oblique; atom id = (body-1)*69 + sphere + 1\n' % (s, s * 1e-4))
            f.write('# columns: id body sphere x y z vx vy vz   (sphere = 0-based index in superball_s3.txt)\n')
            for r in atoms[s]:
                aid, mol = int(r[0]), int(r[1])
                f.write('%d %d %d %s\n' % (aid, mol, (aid - 1) % NSPH, ' '.join('%.17g' % float(v) for v in r[2:8])))

    for line in summary:
        print(line)


if __name__ == '__main__':
    main()
