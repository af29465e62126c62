#!/usr/bin/python3
"""Writes the viewer's prop models with VTK's own sources (run with Debian's /usr/bin/python3).

wand.vtp: a pointer 150 mm long, 4 mm shaft radius, its tip at the origin, pointing along -z
(the shaft runs up +z), so a tracker pose places the tip.
stereotactic_frame.vtp: a base ring 190 x 220 mm (inner) with four posts 120 mm tall, centred
on the origin in its x-y plane, posts rising along +z; roughly a Leksell G frame's size.
"""
import vtk

HERE = __file__.rsplit("/", 1)[0]


def write(poly, name):
    clean = vtk.vtkCleanPolyData()
    clean.SetInputData(poly)
    normals = vtk.vtkPolyDataNormals()
    normals.SetInputConnection(clean.GetOutputPort())
    normals.SplittingOff()
    w = vtk.vtkXMLPolyDataWriter()
    w.SetFileName(f"{HERE}/{name}")
    w.SetInputConnection(normals.GetOutputPort())
    w.SetDataModeToBinary()
    w.SetCompressorTypeToZLib()
    if not w.Write():
        raise SystemExit(f"could not write {name}")


def append(*sources):
    a = vtk.vtkAppendPolyData()
    for s in sources:
        s.Update()
        tri = vtk.vtkTriangleFilter()
        tri.SetInputData(s.GetOutput())
        tri.Update()
        a.AddInputData(tri.GetOutput())
    a.Update()
    return a.GetOutput()


def transformed(source, translate=(0, 0, 0), rotate_x=0.0):
    t = vtk.vtkTransform()
    t.Translate(*translate)
    t.RotateX(rotate_x)
    f = vtk.vtkTransformPolyDataFilter()
    f.SetTransform(t)
    f.SetInputConnection(source.GetOutputPort())
    return f


# The wand: cone tip (0..15 mm), shaft (15..150 mm), a grip.
tip = vtk.vtkConeSource()
tip.SetResolution(32)
tip.SetHeight(15)
tip.SetRadius(4)
tip.SetCenter(0, 0, 7.5)
tip.SetDirection(0, 0, -1)
shaft = vtk.vtkCylinderSource()
shaft.SetResolution(32)
shaft.SetRadius(4)
shaft.SetHeight(135)
grip = vtk.vtkCylinderSource()
grip.SetResolution(32)
grip.SetRadius(7)
grip.SetHeight(50)
write(append(tip,
             transformed(shaft, (0, 0, 15 + 67.5), 90),
             transformed(grip, (0, 0, 125), 90)), "wand.vtp")

# The frame: four bars of the base ring and four posts.
parts = []
W, H, T = 190.0, 220.0, 12.0
for (cx, cy, sx, sy) in [(0, H / 2 + T / 2, W + 2 * T, T), (0, -H / 2 - T / 2, W + 2 * T, T),
                         (W / 2 + T / 2, 0, T, H), (-W / 2 - T / 2, 0, T, H)]:
    c = vtk.vtkCubeSource()
    c.SetCenter(cx, cy, 0)
    c.SetXLength(sx)
    c.SetYLength(sy)
    c.SetZLength(T)
    parts.append(c)
for (px, py) in [(W / 2 + T / 2, H / 4), (W / 2 + T / 2, -H / 4), (-W / 2 - T / 2, H / 4),
                 (-W / 2 - T / 2, -H / 4)]:
    p = vtk.vtkCylinderSource()
    p.SetResolution(24)
    p.SetRadius(5)
    p.SetHeight(120)
    parts.append(transformed(p, (px, py, 60), 90))
write(append(*parts), "stereotactic_frame.vtp")
print("wrote wand.vtp and stereotactic_frame.vtp")
