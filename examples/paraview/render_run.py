"""Renders one time step of a magbeads VTK series headless into a PNG: the beads as spheres
coloured by their height above the sandpaper, the contacts as tubes coloured by their normal
force, and the cell's walls as a wireframe.  Touching beads hide the line between their
centres, so the spheres are drawn at a fraction of their radius (--bead-scale, 0.6), ball and
stick.

    pvpython examples/paraview/render_run.py RUN/vtk out.png [--time T] [--size W H]
    python3  examples/paraview/render_run.py RUN/vtk out.png ... [--with vtk]   (python3-vtk9)

RUN/vtk is what a run with `output.vtk: true` writes, or `magbeads vtk RUN`.  The time step is
the last one unless --time T [s] names another (the one nearest T).  Under pvpython the
script uses ParaView's own pipeline (paraview.simple); under a Python without ParaView, or with
--with vtk, it builds the same picture from VTK's classes.  Debian's ParaView and VTK draw through X: without a
display, run either under `xvfb-run -a`.
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('series', help="the series' folder (beads.pvd, contacts.pvd, cell.vtp)")
    ap.add_argument('png', help='the image to write')
    ap.add_argument('--time', type=float, default=None, help='simulated time [s] (default: the last)')
    ap.add_argument('--size', type=int, nargs=2, default=[1200, 900], metavar=('W', 'H'))
    ap.add_argument('--bead-scale', type=float, default=0.6, help='sphere radius / bead radius (default 0.6)')
    ap.add_argument('--with', dest='backend', choices=['auto', 'paraview', 'vtk'], default='auto',
                    help='draw with ParaView (paraview.simple), VTK alone, or ParaView where it imports (auto)')
    return ap.parse_args()


def collection(path):
    """[(time [s], file path)] of a .pvd collection."""
    root = ET.parse(path).getroot()
    base = os.path.dirname(path)
    return [(float(d.get('timestep')), os.path.join(base, d.get('file'))) for d in root.iter('DataSet')]


def nearest(entries, t):
    return entries[-1] if t is None else min(entries, key=lambda e: abs(e[0] - t))


# ParaView: the series opened as time series, the view set to the chosen time.
def render_paraview(args):
    from paraview import simple as pv
    beads = pv.PVDReader(FileName=os.path.join(args.series, 'beads.pvd'))
    contacts = pv.PVDReader(FileName=os.path.join(args.series, 'contacts.pvd'))
    cell = pv.XMLPolyDataReader(FileName=[os.path.join(args.series, 'cell.vtp')])
    t, _ = nearest([(x, None) for x in beads.TimestepValues or [0.0]], args.time)
    view = pv.CreateView('RenderView')
    view.ViewSize = args.size
    view.ViewTime = t
    if hasattr(view, 'UseColorPaletteForBackground'):
        view.UseColorPaletteForBackground = 0  # ParaView 5.10 on: else the palette's background
    view.Background = [1, 1, 1]
    view.OrientationAxesVisibility = 0

    # Spheres: the unit-diameter glyph scaled by 2 r (radius_m), times the bead scale.
    spheres = pv.Glyph(Input=beads, GlyphType='Sphere')
    spheres.ScaleArray = ['POINTS', 'radius_m']
    spheres.ScaleFactor = 2.0 * args.bead_scale
    spheres.GlyphMode = 'All Points'
    spheres.GlyphType.ThetaResolution = 24
    spheres.GlyphType.PhiResolution = 16
    shown = pv.Show(spheres, view)
    pv.ColorBy(shown, ('POINTS', 'height_m'))
    height = pv.GetColorTransferFunction('height_m')
    height.ApplyPreset('Viridis (matplotlib)', True)
    shown.SetScalarBarVisibility(view, True)
    bar = pv.GetScalarBar(height, view)
    bar.Title, bar.ComponentTitle = 'height above the sandpaper [m]', ''
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]

    # Contacts: tubes a tenth of a bead thick, coloured by normal force.
    radius = beads.PointData['radius_m'].GetRange()[1]
    tubes = pv.Tube(Input=contacts)
    tubes.Radius = 0.1 * radius
    tubes.NumberofSides = 12
    tshown = pv.Show(tubes, view)
    pv.ColorBy(tshown, ('CELLS', 'normal_force_N'))
    force = pv.GetColorTransferFunction('normal_force_N')
    force.ApplyPreset('Inferno (matplotlib)', True)

    walls = pv.Show(cell, view)
    walls.SetRepresentationType('Wireframe')
    walls.AmbientColor = walls.DiffuseColor = [0.3, 0.3, 0.3]

    view.CameraPosition = [0.5, -1.0, 1.2]
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.ResetCamera()
    pv.Render(view)
    pv.SaveScreenshot(args.png, view, ImageResolution=args.size)
    # Views and sources go before the interpreter ends: left to its teardown, Debian's
    # ParaView 5.11 under Xvfb aborts (GLXBadContext) after the PNG is written.
    for v in pv.GetViews():
        pv.Delete(v)
    for proxy in list(pv.GetSources().values()):
        pv.Delete(proxy)
    return t


# VTK alone: the same picture from the files of the chosen time step.
def render_vtk(args):
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL back end)
    from vtkmodules.vtkCommonDataModel import vtkDataObject
    from vtkmodules.vtkFiltersCore import vtkGlyph3D, vtkTubeFilter
    from vtkmodules.vtkFiltersSources import vtkSphereSource
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.vtkRenderingCore import (vtkActor, vtkColorTransferFunction, vtkPolyDataMapper,
                                             vtkRenderWindow, vtkRenderer, vtkWindowToImageFilter)

    t, beads_file = nearest(collection(os.path.join(args.series, 'beads.pvd')), args.time)
    _, contacts_file = nearest(collection(os.path.join(args.series, 'contacts.pvd')), t)

    def read(path):
        r = vtkXMLPolyDataReader()
        r.SetFileName(path)
        r.Update()
        return r

    beads, contacts, cell = read(beads_file), read(contacts_file), read(os.path.join(args.series, 'cell.vtp'))
    radius = beads.GetOutput().GetPointData().GetArray('radius_m').GetValue(0)

    def colour_map(stops):
        lut = vtkColorTransferFunction()
        for x, rgb in stops:
            lut.AddRGBPoint(x, *rgb)
        return lut

    # Spheres: unit spheres scaled by radius_m times the bead scale, coloured by height_m.
    sphere = vtkSphereSource()
    sphere.SetRadius(1.0)
    sphere.SetThetaResolution(24)
    sphere.SetPhiResolution(16)
    glyphs = vtkGlyph3D()
    glyphs.SetInputConnection(beads.GetOutputPort())
    glyphs.SetSourceConnection(sphere.GetOutputPort())
    points = vtkDataObject.FIELD_ASSOCIATION_POINTS
    glyphs.SetInputArrayToProcess(0, 0, 0, points, 'radius_m')
    glyphs.SetInputArrayToProcess(3, 0, 0, points, 'height_m')
    glyphs.SetScaleModeToScaleByScalar()
    glyphs.SetColorModeToColorByScalar()
    glyphs.SetScaleFactor(args.bead_scale)
    glyphs.Update()
    lo, hi = beads.GetOutput().GetPointData().GetArray('height_m').GetRange()
    viridis = [(0.0, (0.267, 0.005, 0.329)), (0.25, (0.229, 0.322, 0.546)), (0.5, (0.128, 0.567, 0.551)),
               (0.75, (0.369, 0.789, 0.383)), (1.0, (0.993, 0.906, 0.144))]
    bead_mapper = vtkPolyDataMapper()
    bead_mapper.SetInputConnection(glyphs.GetOutputPort())
    bead_mapper.SetLookupTable(colour_map([(lo + x * (hi - lo), c) for x, c in viridis]))
    bead_mapper.SetScalarModeToUsePointFieldData()
    bead_mapper.SelectColorArray('height_m')
    bead_mapper.SetScalarRange(lo, hi)

    # Contacts: tubes a tenth of a bead thick, coloured by normal_force_N (cell data).
    tubes = vtkTubeFilter()
    tubes.SetInputConnection(contacts.GetOutputPort())
    tubes.SetRadius(0.1 * radius)
    tubes.SetNumberOfSides(12)
    flo, fhi = contacts.GetOutput().GetCellData().GetArray('normal_force_N').GetRange()
    inferno = [(0.0, (0.001, 0.0, 0.014)), (0.5, (0.735, 0.216, 0.330)), (1.0, (0.988, 0.998, 0.645))]
    tube_mapper = vtkPolyDataMapper()
    tube_mapper.SetInputConnection(tubes.GetOutputPort())
    tube_mapper.SetLookupTable(colour_map([(flo + x * (fhi - flo), c) for x, c in inferno]))
    tube_mapper.SetScalarModeToUseCellFieldData()
    tube_mapper.SelectColorArray('normal_force_N')
    tube_mapper.SetScalarRange(flo, fhi)

    cell_mapper = vtkPolyDataMapper()
    cell_mapper.SetInputConnection(cell.GetOutputPort())
    cell_mapper.ScalarVisibilityOff()

    renderer = vtkRenderer()
    renderer.SetBackground(1, 1, 1)
    for mapper, wire in ((bead_mapper, False), (tube_mapper, False), (cell_mapper, True)):
        actor = vtkActor()
        actor.SetMapper(mapper)
        if wire:
            actor.GetProperty().SetRepresentationToWireframe()
            actor.GetProperty().SetColor(0.3, 0.3, 0.3)
        renderer.AddActor(actor)
    camera = renderer.GetActiveCamera()
    camera.SetPosition(0.5, -1.0, 1.2)
    camera.SetFocalPoint(0, 0, 0)
    camera.SetViewUp(0, 0, 1)
    renderer.ResetCamera()

    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(*args.size)
    window.AddRenderer(renderer)
    window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.Update()
    png = vtkPNGWriter()
    png.SetFileName(args.png)
    png.SetInputConnection(grab.GetOutputPort())
    png.Write()
    return t


def main():
    args = parse_args()
    how, render = 'VTK', render_vtk
    if args.backend != 'vtk':
        try:
            import paraview.simple  # noqa: F401
            how, render = 'ParaView', render_paraview
        except ImportError:
            if args.backend == 'paraview':
                raise
    t = render(args)
    if not os.path.exists(args.png):
        print(f'render_run.py: {how} wrote no {args.png}', file=sys.stderr)
        return 1
    print(f'render_run.py: t = {t} s drawn with {how} into {args.png}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
