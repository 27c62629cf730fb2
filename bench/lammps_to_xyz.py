#!/usr/bin/env python3
"""Converts a LAMMPS data file of the peer benchmark (atom_style hybrid sphere dipole,
written by write_data) into an extended-XYZ start state for magbeads (init.kind: file).

    python3 bench/lammps_to_xyz.py start.data start.xyz

The peer's frame is ours: floor contact plane at z = xi = 85 um, lid at h = 1.8 mm,
z_cell(0) = 0, so positions are copied unchanged (SI units on both sides)."""
import sys


def main(src, dst):
    lines = open(src).read().splitlines()
    atoms, vel, section = {}, {}, None
    for ln in lines:
        s = ln.split('#')[0].strip()
        if not s:
            continue
        if s in ('Atoms', 'Velocities', 'Masses'):
            section = s
            continue
        if section == 'Atoms':
            f = s.split()
            atoms[int(f[0])] = tuple(float(v) for v in f[2:5])
        elif section == 'Velocities':
            f = s.split()
            vel[int(f[0])] = tuple(float(v) for v in f[1:7])
    ids = sorted(atoms)
    with open(dst, 'w') as out:
        out.write(f"{len(ids)}\n")
        out.write('Lattice="0.06 0 0 0 0.06 0 0 0 0.0018" Origin="0 0 0" '
                  'Properties=species:S:1:pos:R:3:velo:R:3:omega:R:3 Time=0 pbc="F F F"\n')
        for i in ids:
            x, y, z = atoms[i]
            v = vel.get(i, (0.0,) * 6)
            out.write("Fe %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n" % ((x, y, z) + v))


if __name__ == '__main__':
    main(sys.argv[1], sys.argv[2])
