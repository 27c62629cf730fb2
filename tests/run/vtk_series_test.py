#!/usr/bin/env python3
"""A run's VTK series read back by VTK's own reader (python3-vtk9), checked against the run.

    vtk_series_test.py MAGBEADS SCENE WORKDIR

runs SCENE with output.vtk on into WORKDIR/run, converts the same run after the fact with
`magbeads vtk` into WORKDIR/after, and reads both series with vtkXMLPolyDataReader: the
collections' times are the snapshots' times; each beads file has one point and one vertex per
bead at the snapshot's positions with the named fields and their units; each contacts file has
one line per contact of the analysis' rule, recomputed here from the snapshot's positions,
with the overlap and the normal force of Eq. 4 recomputed from its velocities; the cell file
holds the walls.  Exits 77 (skipped) without python3-vtk9.
"""
import math
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

try:
    import numpy as np
    from vtkmodules.vtkCommonCore import vtkCommand
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
except ImportError as e:
    print(f"SKIP: this Python cannot import VTK's reader and numpy ({e}); with Debian's python3 and "
          "python3-vtk9, python3-numpy installed (debian-packages.txt) the test runs")
    sys.exit(77)

SKIP = 77
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
    return cond


# ---------------------------------------------------------------------------------------
# The run's own files: snapshots, resolved scene, summary
# ---------------------------------------------------------------------------------------

def read_xyz(path):
    """N, time, z_cell, cell size, positions and velocities of an extended-XYZ snapshot."""
    with open(path) as f:
        lines = f.read().splitlines()
    n = int(lines[0])
    head = lines[1]
    props = re.search(r'Properties=(\S+)', head).group(1).split(':')
    lattice = [float(v) for v in re.search(r'Lattice="([^"]*)"', head).group(1).split()]
    origin = [float(v) for v in re.search(r'Origin="([^"]*)"', head).group(1).split()]
    cols, k = {}, 0
    for i in range(0, len(props), 3):
        cols[props[i]] = (k, int(props[i + 2]))
        k += int(props[i + 2])
    rows = [l.split() for l in lines[2:2 + n]]
    def column(name):
        b, c = cols[name]
        return np.array([[float(r[b + m]) for m in range(c)] for r in rows])
    return {
        'n': n,
        'time': float(re.search(r'Time=(\S+)', head).group(1)),
        'diameter': float(re.search(r'diameter=(\S+)', head).group(1)),
        'lx': lattice[0], 'ly': lattice[4], 'h': lattice[8], 'z_cell': origin[2],
        'periodic': 'pbc="T T' in head,
        'pos': column('pos'), 'vel': column('velo'),
        'size': os.path.getsize(path),
    }


def read_resolved(path):
    """The resolved scene as {"section.key": value text}."""
    out, section = {}, None
    for line in open(path):
        line = line.rstrip('\n')
        if not line or line.startswith('#'):
            continue
        if not line.startswith(' '):
            section = line.split(':')[0]
        elif not line.startswith('    '):
            k, _, v = line.strip().partition(':')
            out[section + '.' + k] = v.strip()
    return out


def run_snapshots(run_dir):
    """(tag, snapshot) in time order: snap_NNNNNN.xyz, then final.xyz."""
    d = os.path.join(run_dir, 'snapshots')
    names = sorted(f for f in os.listdir(d) if f.startswith('snap_') and f.endswith('.xyz'))
    names += [f for f in ('final.xyz', 'failed.xyz') if os.path.exists(os.path.join(d, f))]
    return [(os.path.splitext(f)[0].replace('snap_', ''), read_xyz(os.path.join(d, f))) for f in names]


# ---------------------------------------------------------------------------------------
# The contact rule and law, recomputed here from a snapshot
# ---------------------------------------------------------------------------------------

class Law:
    def __init__(self, run_dir):
        import json
        summary = json.load(open(os.path.join(run_dir, 'summary.json')))
        scene = read_resolved(os.path.join(run_dir, 'scene.resolved.yaml'))
        par, der = summary['parameters'], summary['derived']
        self.k_n = par['k_n_N_per_m']
        self.xi = par['sandpaper_thickness_m']
        self.gamma = {0: der['gamma_n_bead_kg_per_s'], 1: der['gamma_n_floor_kg_per_s'],
                      2: der['gamma_n_lid_kg_per_s'], 3: der['gamma_n_side_kg_per_s']}
        self.tol = float(scene['analysis.contact_tol'])
        self.amplitude = der['amplitude_m']
        self.omega = 2 * math.pi * par['frequency_Hz']
        self.phase = float(scene['cell.phase'])

    def v_cell(self, t):
        return self.amplitude * self.omega * math.cos(self.omega * t + self.phase)


def expected_contacts(s, law):
    """{(i, j or kind-tagged wall, kind): (overlap, normal force, force bound)} of the rule."""
    a, R = s['diameter'], 0.5 * s['diameter']
    pos, vel = s['pos'], s['vel']
    out = {}
    sep = pos[None, :, :] - pos[:, None, :]  # sep[i, j] = r_j - r_i
    if s['periodic']:
        sep[..., 0] -= s['lx'] * np.round(sep[..., 0] / s['lx'])
        sep[..., 1] -= s['ly'] * np.round(sep[..., 1] / s['ly'])
    dist = np.sqrt((sep ** 2).sum(axis=2))
    for i, j in zip(*np.nonzero(np.triu(dist < a * (1 + law.tol), k=1))):
        d, r = sep[i, j], dist[i, j]
        rate = (vel[j] - vel[i]) @ d / r
        f = law.k_n * (a - r) - law.gamma[0] * rate if r < a else 0.0
        out[(int(i), int(j), 0)] = (a - r, f, 0.0)
    vc = law.v_cell(s['time'])
    for i in range(s['n']):
        x, y, z = pos[i]
        vx, vy, vz = vel[i][0], vel[i][1], vel[i][2] - vc
        walls = [(1, 'floor', z - (s['z_cell'] + law.xi) - R, vz),
                 (2, 'lid', (s['z_cell'] + s['h'] - z) - R, -vz)]
        if not s['periodic']:
            walls += [(3, 'x0', x - R, vx), (3, 'x1', s['lx'] - x - R, -vx),
                      (3, 'y0', y - R, vy), (3, 'y1', s['ly'] - y - R, -vy)]
        for kind, name, gap, rate in walls:
            if gap < law.tol * a:
                f = -law.k_n * gap - law.gamma[kind] * rate if gap < 0 else 0.0
                # The floor's dashpot may take the tilted normal (Eq. 6): |v . n - v_z| <= |v| |n - e_z|.
                bound = law.gamma[kind] * math.sqrt(vx * vx + vy * vy + vz * vz) * 0.1 if kind == 1 else 0.0
                out[(i, name, kind)] = (-gap, f, bound)
    return out


# ---------------------------------------------------------------------------------------
# Reading the series with VTK
# ---------------------------------------------------------------------------------------

def read_vtp(path):
    """The PolyData VTK reads from path; a VTK error or warning fails the check."""
    reader = vtkXMLPolyDataReader()
    errors = []
    reader.AddObserver(vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    reader.AddObserver(vtkCommand.WarningEvent, lambda o, e: errors.append(e))
    reader.SetFileName(path)
    check(reader.CanReadFile(path), f'{path}: vtkXMLPolyDataReader cannot read it')
    reader.Update()
    check(not errors and reader.GetErrorCode() == 0, f'{path}: the reader reported {errors}')
    return reader.GetOutput()


def arrays(data):
    """{name: numpy array} of a vtkFieldData / vtkPointData / vtkCellData."""
    return {data.GetArrayName(k): vtk_to_numpy(data.GetArray(k)) for k in range(data.GetNumberOfArrays())}


def read_pvd(path):
    root = ET.parse(path).getroot()
    check(root.get('type') == 'Collection', f'{path}: not a Collection')
    return [(float(d.get('timestep')), d.get('file')) for d in root.iter('DataSet')]


def xml_head(path):
    """The file's XML before its appended binary block."""
    data = open(path, 'rb').read()
    return data[:data.index(b'<AppendedData')].decode()


# The arrays each file must hold, with the unit its comment gives them.
BEAD_FIELDS = {'radius_m': '[m]', 'velocity_m_per_s': '[m/s]', 'angular_velocity_rad_per_s': '[rad/s]',
               'height_m': '[m]', 'at_lid': '[1]', 'chain': '[1]', 'contacts': '[1]', 'wall_contacts': '[1]',
               'domain': '[1]'}
CONTACT_FIELDS = {'normal_force_N': '[N]', 'overlap_m': '[m]', 'kind': ': 0 bead-bead, 1 floor'}
TIME_FIELDS = {'TimeValue': '[s]', 'B_T': '[T]', 'z_cell_m': '[m]'}


def check_units_documented(path, fields):
    head = xml_head(path)
    for name, unit in fields.items():
        check(re.search(re.escape(name) + r'\s*' + re.escape(unit), head),
              f'{path}: its comment does not give {name} with its unit {unit}')


def check_beads(path, tag, s, law):
    d = read_vtp(path)
    n = s['n']
    check(d.GetNumberOfPoints() == n, f'{path}: {d.GetNumberOfPoints()} points for {n} beads')
    check(d.GetNumberOfVerts() == n, f'{path}: {d.GetNumberOfVerts()} vertices for {n} beads')
    pts = vtk_to_numpy(d.GetPoints().GetData())
    check(np.array_equal(pts, s['pos']), f'{path}: points are not the snapshot positions')
    pd = arrays(d.GetPointData())
    check(set(pd) == set(BEAD_FIELDS), f'{path}: point data {sorted(pd)}, expected {sorted(BEAD_FIELDS)}')
    check_units_documented(path, {**BEAD_FIELDS, **TIME_FIELDS})
    fd = arrays(d.GetFieldData())
    check(fd['TimeValue'][0] == s['time'], f'{path}: TimeValue {fd["TimeValue"][0]} is not the snapshot time')
    check(fd['z_cell_m'][0] == s['z_cell'], f'{path}: z_cell_m is not the snapshot Origin z')
    check(np.all(pd['radius_m'] == 0.5 * s['diameter']), f'{path}: radius_m is not a/2 in m')
    check(np.array_equal(pd['velocity_m_per_s'], s['vel']), f'{path}: velocity_m_per_s is not the snapshot velo')
    height = s['pos'][:, 2] - s['z_cell'] - law.xi
    check(np.allclose(pd['height_m'], height, rtol=0, atol=1e-15), f'{path}: height_m is not z - z_cell - xi')
    lid = height > 0.5 * (s['h'] - law.xi)
    check(np.array_equal(pd['at_lid'].astype(bool), lid), f'{path}: at_lid is not the half-height rule')
    return d, pd


def check_contacts(path, s, law, bead_fields, exact_floor):
    d = read_vtp(path)
    n = s['n']
    want = expected_contacts(s, law)
    cd = arrays(d.GetCellData())
    check(set(cd) == set(CONTACT_FIELDS), f'{path}: cell data {sorted(cd)}, expected {sorted(CONTACT_FIELDS)}')
    check_units_documented(path, {**CONTACT_FIELDS, **TIME_FIELDS})
    check(d.GetNumberOfLines() == len(want), f'{path}: {d.GetNumberOfLines()} lines, {len(want)} contacts by the rule')
    check(d.GetNumberOfCells() == d.GetNumberOfLines(), f'{path}: cells other than lines')
    pts = vtk_to_numpy(d.GetPoints().GetData())
    check(np.array_equal(pts[:n], s['pos']), f'{path}: the first points are not the bead centres')
    conn = vtk_to_numpy(d.GetLines().GetConnectivityArray()).reshape(-1, 2)
    got = {}
    per_bead, per_bead_walls = np.zeros(n, int), np.zeros(n, int)
    for c, (i, j) in enumerate(conn):
        kind = int(cd['kind'][c])
        if kind == 0:
            key = (min(i, j), max(i, j), 0)
            per_bead[i] += 1
            per_bead[j] += 1
        else:
            w = pts[j]
            name = {1: 'floor', 2: 'lid'}.get(kind)
            if kind == 3:
                name = ('x0' if w[0] == 0 else 'x1') if w[0] in (0, s['lx']) else ('y0' if w[1] == 0 else 'y1')
            key = (i, name, kind)
            per_bead_walls[i] += 1
        got[key] = (cd['overlap_m'][c], cd['normal_force_N'][c])
    check(set(got) == set(want), f'{path}: contacts differ from the rule: extra {sorted(set(got) - set(want))[:5]}, '
          f'missing {sorted(set(want) - set(got))[:5]}')
    worst = 0.0
    for key in set(got) & set(want):
        (ov, f), (ov_want, f_want, bound) = got[key], want[key]
        check(abs(ov - ov_want) <= 1e-15, f'{path}: overlap of {key} is {ov}, expected {ov_want} m')
        tol = 1e-12 + 1e-9 * abs(f_want) + (0.0 if exact_floor else bound)
        worst = max(worst, abs(f - f_want))
        check(abs(f - f_want) <= tol, f'{path}: normal force of {key} is {f} N, Eq. 4 gives {f_want} N')
    check(np.array_equal(bead_fields['contacts'], per_bead), f'{path}: beads\' contacts are not their bead lines')
    check(np.array_equal(bead_fields['wall_contacts'], per_bead_walls), f'{path}: wall_contacts are not the wall lines')
    # Chains are the connected components of the bead-bead lines.
    chain = bead_fields['chain']
    for (i, j, kind) in (k for k in got if k[2] == 0):
        check(chain[i] == chain[j], f'{path}: beads {i} and {j} touch but lie in chains {chain[i]}, {chain[j]}')
    parent = list(range(n))
    def find(i):
        while parent[i] != i:
            i = parent[i]
        return i
    for (i, j, kind) in (k for k in got if k[2] == 0):
        parent[find(i)] = find(j)
    check(len(set(chain)) == len({find(i) for i in range(n)}), f'{path}: chain ids are not the components')
    fd = arrays(d.GetFieldData())
    check(fd['TimeValue'][0] == s['time'], f'{path}: TimeValue is not the snapshot time')
    check(fd['floor_tilts'][0] == (0 if exact_floor else 1), f'{path}: floor_tilts says {fd["floor_tilts"][0]}')
    return d, got


def check_cell(path, s, law):
    d = read_vtp(path)
    cd = arrays(d.GetCellData())
    kinds = sorted(int(k) for k in cd['kind'])
    check(kinds == ([1, 2] if s['periodic'] else [1, 2, 3, 3, 3, 3]), f'{path}: wall kinds {kinds}')
    check(d.GetNumberOfPolys() == len(kinds), f'{path}: {d.GetNumberOfPolys()} polygons')
    b = d.GetBounds()
    want = (0, s['lx'], 0, s['ly'], law.xi, s['h'])
    check(all(abs(x - y) < 1e-15 for x, y in zip(b, want)), f'{path}: bounds {b}, expected {want}')


def check_series(series, run_dir, exact_floor, check_size):
    """One series folder against the run's snapshots; returns {tag: (beads, contacts)} read.
    check_size: each time step's two files together are no larger than its XYZ snapshot."""
    law = Law(run_dir)
    snaps = run_snapshots(run_dir)
    # The collections list every snapshot once, in time order, with its time; a final snapshot
    # at the time of the last numbered one is not listed twice.
    listed = []
    for tag, s in snaps:
        if not listed or s['time'] > listed[-1][1]['time']:
            listed.append((tag, s))
    for kind in ('beads', 'contacts'):
        entries = read_pvd(os.path.join(series, kind + '.pvd'))
        check([t for t, _ in entries] == [s['time'] for _, s in listed],
              f'{series}/{kind}.pvd: times {[t for t, _ in entries]}, snapshots at {[s["time"] for _, s in listed]}')
        check([f for _, f in entries] == [f'{kind}_{tag}.vtp' for tag, _ in listed],
              f'{series}/{kind}.pvd: files {[f for _, f in entries]}')
    check(len(listed) >= 3, f'{series}: only {len(listed)} time steps')
    out = {}
    for tag, s in listed:
        bpath = os.path.join(series, f'beads_{tag}.vtp')
        cpath = os.path.join(series, f'contacts_{tag}.vtp')
        _, bead_fields = check_beads(bpath, tag, s, law)
        _, contacts = check_contacts(cpath, s, law, bead_fields, exact_floor)
        # Binary: the beads and their contacts take less room than the snapshot's text.
        size = os.path.getsize(bpath) + os.path.getsize(cpath)
        check(size <= s['size'] or not check_size,
              f'{series}: beads_{tag} + contacts_{tag} take {size} bytes, the snapshot {s["size"]}')
        out[tag] = (bead_fields, contacts)
        print(f'{series}: t = {s["time"]} s: {s["n"]} beads, {len(contacts)} contact lines, '
              f'{size} bytes against {s["size"]} of XYZ')
    check_cell(os.path.join(series, 'cell.vtp'), listed[0][1], law)
    return out


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    magbeads, scene, work = sys.argv[1:]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    run_dir, after = os.path.join(work, 'run'), os.path.join(work, 'after')
    subprocess.run([magbeads, 'run', scene, '-o', run_dir, '--set', 'output.vtk=true'], check=True)
    subprocess.run([magbeads, 'vtk', run_dir, '-o', after], check=True)
    # The conversion refuses to write over an earlier series, as every command does.
    again = subprocess.run([magbeads, 'vtk', run_dir, '-o', after], capture_output=True, text=True)
    check(again.returncode == 2 and 'already holds files' in again.stderr,
          f'a second conversion into {after} exited {again.returncode}: {again.stderr}')

    # At 60 beads the files' XML heads (about 3 kB each, with the comments that give the units)
    # outweigh the arrays, so the sizes are compared on a run of 400 beads, below.
    during = check_series(os.path.join(run_dir, 'vtk'), run_dir, exact_floor=False, check_size=False)
    later = check_series(after, run_dir, exact_floor=True, check_size=False)
    # The run's series and the conversion agree: the same beads, the same contacts, the same
    # bead-bead forces (only the floor's may differ, by the sandpaper's tilt).
    check(sorted(during) == sorted(later), 'the run and the conversion list different time steps')
    for tag in set(during) & set(later):
        (bd, cd), (bl, cl) = during[tag], later[tag]
        for name in BEAD_FIELDS:
            check(np.array_equal(bd[name], bl[name]), f'{tag}: {name} differs between the run and the conversion')
        check(set(cd) == set(cl), f'{tag}: the contact lines differ between the run and the conversion')
        for key in set(cd) & set(cl):
            if key[2] != 1:
                check(cd[key] == cl[key], f'{tag}: contact {key} differs between the run and the conversion')

    # 400 beads in 30 mm x 30 mm: binary (compressed) beads and contacts take less room than
    # the XYZ text, at rest (t = 0, velocities 0) and moving.
    big = os.path.join(work, 'big')
    subprocess.run([magbeads, 'run', scene, '-o', big, '--set', 'output.vtk=true', '--set', 'init.n=400',
                    '--set', 'cell={lx: 30 mm, ly: 30 mm, h: 1.8 mm}', '--set', 'run.duration=4 ms',
                    '--set', 'output.snapshot_interval=2 ms'], check=True)
    check_series(os.path.join(big, 'vtk'), big, exact_floor=False, check_size=True)

    for f in failures[:40]:
        print('FAIL:', f)
    if failures:
        print(f'{len(failures)} check(s) failed')
        return 1
    print('every check holds')
    return 0


if __name__ == '__main__':
    sys.exit(main())
