#!/usr/bin/env python3
"""examples/paraview/render_run.py renders a run's VTK series headless into a PNG.

    paraview_example_test.py MAGBEADS SCENE WORKDIR RENDERER paraview|vtk

runs SCENE with output.vtk on into WORKDIR/run, then the example under RENDERER (pvpython, or
a Python with python3-vtk9) drawing with ParaView or VTK alone (its --with), under `xvfb-run -a` when there is no display, and checks the
PNG: its size, beads covering part of it, and the many shades of spheres coloured by height.
Exits 77 (skipped), saying why, without the renderer, without VTK's Python to read the PNG,
or without a display or xvfb-run.
"""
import os
import shutil
import subprocess
import sys

SKIP = 77


def skip(why):
    print('SKIP:', why)
    sys.exit(SKIP)


try:
    import numpy as np
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
except ImportError as e:
    skip(f'this Python cannot import VTK and numpy ({e}), which read the PNG back (python3-vtk9, python3-numpy)')


def main():
    magbeads, scene, work, renderer, backend = sys.argv[1:6]
    if not renderer:
        skip('no pvpython was found when the build was configured (it comes with Debian\'s paraview package; '
             'configure again after installing it)')
    if not shutil.which(renderer):
        skip(f'no renderer {renderer} here')
    prefix = []
    if not os.environ.get('DISPLAY'):
        if not shutil.which('xvfb-run'):
            skip('no display and no xvfb-run (package xvfb) to render on')
        prefix = ['xvfb-run', '-a', '-s', '-screen 0 1024x768x24']
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    run_dir = os.path.join(work, 'run')
    subprocess.run([magbeads, 'run', scene, '-o', run_dir, '--set', 'output.vtk=true'], check=True,
                   stderr=subprocess.DEVNULL)
    example = os.path.join(os.path.dirname(__file__), '..', '..', 'examples', 'paraview', 'render_run.py')
    png = os.path.join(work, 'beads.png')
    w, h = 480, 360
    r = subprocess.run(prefix + [renderer, example, os.path.join(run_dir, 'vtk'), png, '--size', str(w), str(h),
                                '--with', backend],
                       capture_output=True, text=True, timeout=300)
    print(r.stdout, r.stderr)
    if r.returncode != 0 or not os.path.exists(png):
        print(f'FAIL: the example exited {r.returncode} and wrote {"a" if os.path.exists(png) else "no"} {png}')
        return 1

    reader = vtkPNGReader()
    reader.SetFileName(png)
    reader.Update()
    img = reader.GetOutput()
    dims = img.GetDimensions()
    pixels = vtk_to_numpy(img.GetPointData().GetScalars())[:, :3].astype(int)
    failures = []
    if (dims[0], dims[1]) != (w, h):
        failures.append(f'the PNG is {dims[0]} x {dims[1]}, asked for {w} x {h}')
    drawn = np.any(pixels < 245, axis=1)  # not the white background
    coverage = drawn.mean()
    shades = len({tuple(p) for p in pixels[drawn]})
    # Colour: beads coloured by height are far from grey (max - min channel), and many shades.
    coloured = (pixels.max(axis=1) - pixels.min(axis=1) > 60).mean()
    print(f'{png}: {dims[0]} x {dims[1]}, {coverage:.1%} drawn, {coloured:.1%} coloured, {shades} shades')
    if not 0.02 < coverage < 0.95:
        failures.append(f'{coverage:.1%} of the image is drawn')
    if coloured < 0.01:
        failures.append(f'only {coloured:.1%} of the pixels are coloured: no colour map')
    if shades < 100:
        failures.append(f'only {shades} shades: no shaded spheres')
    for f in failures:
        print('FAIL:', f)
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
