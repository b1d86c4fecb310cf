"""3D views for make-pictures, rendered by ParaView's pvbatch:

    xvfb-run -a -s "-screen 0 1920x1080x24" pvbatch pv_view3d.py JOBS.json

JOBS.json is a list of {"png", "ground", "iso", "title"}: ground.vtk (the
ground and roofs as a structured grid with point arrays height, building) and
the fluid iso-surface (VTK PolyData; "" = none). The city is drawn as a
surface coloured by height (warm colours, roofs grey), the water in blue,
seen obliquely from the south-west. Debian's ParaView renders through X only,
hence xvfb-run on a headless machine.
"""
import json
import sys

from paraview.simple import (Calculator, ColorBy, Delete, GetActiveViewOrCreate, GetColorTransferFunction,
                             LegacyVTKReader, Render, ResetCamera, SaveScreenshot, Show, Text, UpdatePipeline)


def render(job, view):
    ground = LegacyVTKReader(FileNames=[job["ground"]])
    UpdatePipeline(proxy=ground)
    b = ground.GetDataInformation().GetBounds()
    # Roofs grey: colour by height on the ground, and by a value below the
    # range on roofs (the lookup table's below-range colour).
    zlo, zhi = b[4], b[5]
    if zhi <= zlo:
        zhi = zlo + 1.0
    below = zlo - 1.0 - (zhi - zlo)
    paint = Calculator(Input=ground)
    paint.ResultArrayName = "paint"
    paint.Function = "if(building > 0.5, %r, height)" % below
    rep = Show(paint, view)
    rep.SetRepresentationType("Surface")
    ColorBy(rep, ("POINTS", "paint"))
    lut = GetColorTransferFunction("paint")
    # Ground from light sand (lowest) to brown (highest), never blue; a
    # margin below the lowest ground, so that flat ground is never read as
    # below the range (the roofs' grey).
    lo = zlo - 0.02 * (zhi - zlo) - 1e-3
    lut.RGBPoints = [lo, 0.93, 0.89, 0.80, zhi, 0.55, 0.40, 0.25]
    lut.ColorSpace = "RGB"
    lut.AutomaticRescaleRangeMode = "Never"
    lut.UseBelowRangeColor = 1
    lut.BelowRangeColor = [0.6, 0.6, 0.6]
    made = [paint, ground]
    if job["iso"]:
        iso = LegacyVTKReader(FileNames=[job["iso"]])
        UpdatePipeline(proxy=iso)
        ib = iso.GetDataInformation().GetBounds()
        b = [min(b[0], ib[0]), max(b[1], ib[1]), min(b[2], ib[2]), max(b[3], ib[3]), min(b[4], ib[4]),
             max(b[5], ib[5])]
        r = Show(iso, view)
        r.SetRepresentationType("Surface")
        r.ColorArrayName = ["POINTS", ""]
        r.DiffuseColor = [0.12, 0.38, 0.85]
        r.AmbientColor = [0.12, 0.38, 0.85]
        r.Specular = 0.4
        made.append(iso)
    title = Text(Text=job["title"])
    t = Show(title, view)
    t.FontSize = 28
    t.Color = [0, 0, 0]
    t.WindowLocation = "Upper Center"
    made.append(title)

    cx, cy, cz = (b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2
    span = max(b[1] - b[0], b[3] - b[2])
    view.CameraFocalPoint = [cx, cy, cz]
    view.CameraPosition = [cx - 0.55 * span, cy - 0.85 * span, cz + 0.6 * span]
    view.CameraViewUp = [0, 0, 1]
    ResetCamera(view)
    view.GetActiveCamera().Dolly(1.3)
    Render(view)
    SaveScreenshot(job["png"], view, ImageResolution=[1600, 1000])
    for p in made:
        Delete(p)
    print("pv_view3d: %s" % job["png"])


def main():
    jobs = json.load(open(sys.argv[1]))
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [1600, 1000]
    view.Background = [1.0, 1.0, 1.0]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.OrientationAxesVisibility = 1
    for job in jobs:
        render(job, view)


main()
