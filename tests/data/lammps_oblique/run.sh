#!/bin/sh
# Regenerate tests/data/lammps_oblique from scratch (serial LAMMPS, ~1 s).
# Inputs: superball_s3.txt (copy of anchors/lammps/clumps/superball_s3.txt), make_data.py, in.oblique, postprocess.py
# Outputs: data.oblique initial.txt log.oblique reference.txt contacts.txt atoms_step0.txt atoms_end.txt
set -e
cd "$(dirname "$0")"
python3 make_data.py
lmp -in in.oblique -log log.oblique -screen none
python3 postprocess.py
rm -f lmp_bodies.dump lmp_sel.dump lmp_atoms.dump lmp_pairs.dump lmp_ncont.dat
# independent python re-implementation of the LAMMPS scheme (see README), compared with reference.txt (~5 s)
python3 verify_scheme.py
