#!/usr/bin/python3
"""The peer figure: a frame's ESP-mapped 0.001 au isosurface drawn the way VMD and
ChimeraX draw one, by VTK (docs/render.md sets it beside hvcast's pictures of the same frame).

The surface is triangulated by flying edges (marching cubes) on the density grid, coloured by
the ESP interpolated at its vertices on a symmetric red-white-blue scale (VMD's RWB, ChimeraX's
default for ESP), smooth-shaded under a headlight, opaque. The camera is hvcast-render's framing
camera (framing_camera in core/render/camera.cpp, azimuth 20, elevation 25, 35 degree field of
view), or the camera hvcast-render printed (--eye, --target, --up, --fov), so the two programs'
pictures line up. The frame should be the series' middle one (frame05-scan080, the default),
which hvcast's series keeps in its file's orientation: it turns the others to align with it.

Reads data/hcn-hnc/FRAME.{density,esp}.cube.gz with its own cube parser (lengths stay in bohr,
as hvcast's do). Needs python3-vtk9 and xvfb (apt), neither part of the build or the tests:
    xvfb-run -a /usr/bin/python3 scripts/peer-figure.py [--out PNG] [--size WxH] [--frame NAME]
        [--eye X,Y,Z --target X,Y,Z --up X,Y,Z --fov DEG]
"""
import argparse
import gzip
import math
import os

import numpy as np
import vtk
from vtk.util import numpy_support

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data", "hcn-hnc")
ISOVALUE = 0.001  # e/bohr^3, the scene's surface
ESP_RANGE = 0.05  # hartree/e either side of zero, hvcast's legend
BACKGROUND = (0.06, 0.06, 0.08)  # hvcast's


def read_cube(path):
    """A Gaussian cube file as vtkImageData (x fastest, bohr), axis-aligned grids only."""
    with gzip.open(path, "rt") as f:
        lines = f.read().split("\n")
    count, *origin = lines[2].split()[:4]
    axes = [lines[3 + i].split() for i in range(3)]
    dims = [int(a[0]) for a in axes]
    spacing = [float(axes[i][1 + i]) for i in range(3)]
    for i in range(3):
        off = [float(v) for j, v in enumerate(axes[i][1:]) if j != i]
        if dims[i] <= 0 or any(abs(v) > 1e-12 for v in off):
            raise SystemExit(f"{path}: only axis-aligned grids in bohr are read here")
    first = 6 + abs(int(count))
    values = np.array(" ".join(lines[first:]).split(), dtype=np.float64)
    if values.size != dims[0] * dims[1] * dims[2]:
        raise SystemExit(f"{path}: {values.size} values for a {dims} grid")
    # Cube order is z fastest; VTK's is x fastest.
    values = values.reshape(dims).transpose(2, 1, 0).ravel()
    image = vtk.vtkImageData()
    image.SetDimensions(*dims)
    image.SetSpacing(*spacing)
    image.SetOrigin(*(float(v) for v in origin))
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(values, deep=True))
    return image, dims, spacing


def rotate(p, axis, angle):  # Rodrigues, as core/render/camera.cpp
    c, s = math.cos(angle), math.sin(angle)
    return p * c + np.cross(axis, p) * s + axis * (np.dot(axis, p) * (1.0 - c))


def framing_camera(image, dims, spacing, azimuth, elevation, fov):
    """hvcast's framing_camera: the grid's centre, 70 % of its bounding sphere in view."""
    origin = np.array(image.GetOrigin())
    extent = np.array([(n - 1) * h for n, h in zip(dims, spacing)])
    target = origin + 0.5 * extent
    radius = 0.5 * np.linalg.norm(extent)
    distance = 0.7 * radius / math.tan(math.radians(fov) / 2)
    up = np.array([0.0, 1.0, 0.0])
    v = rotate(np.array([0.0, 0.0, distance]), up, math.radians(azimuth))
    right = np.cross(-v / np.linalg.norm(v), up)
    v = rotate(v, right / np.linalg.norm(right), -math.radians(elevation))
    return target + v, target, up


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default=os.path.join(HERE, "..", "docs", "figures",
                                                      "peer-esp-isosurface.png"))
    parser.add_argument("--size", default="480x360")
    parser.add_argument("--frame", default="frame05-scan080")
    vec = lambda text: np.array([float(v) for v in text.split(",")])  # noqa: E731
    parser.add_argument("--eye", type=vec)
    parser.add_argument("--target", type=vec)
    parser.add_argument("--up", type=vec, default=np.array([0.0, 1.0, 0.0]))
    parser.add_argument("--fov", type=float, default=35.0)
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))

    frame = os.path.join(DATA, args.frame)
    density, dims, spacing = read_cube(frame + ".density.cube.gz")
    esp, _, _ = read_cube(frame + ".esp.cube.gz")

    surface = vtk.vtkFlyingEdges3D()
    surface.SetInputData(density)
    surface.SetValue(0, ISOVALUE)
    surface.ComputeNormalsOff()
    normals = vtk.vtkPolyDataNormals()  # smooth shading from the triangles
    normals.SetInputConnection(surface.GetOutputPort())
    normals.SplittingOff()
    coloured = vtk.vtkProbeFilter()  # the ESP at each vertex, trilinear
    coloured.SetInputConnection(normals.GetOutputPort())
    coloured.SetSourceData(esp)

    rwb = vtk.vtkColorTransferFunction()
    rwb.AddRGBPoint(-ESP_RANGE, 1.0, 0.0, 0.0)
    rwb.AddRGBPoint(0.0, 1.0, 1.0, 1.0)
    rwb.AddRGBPoint(ESP_RANGE, 0.0, 0.0, 1.0)
    rwb.ClampingOn()
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(coloured.GetOutputPort())
    mapper.SetLookupTable(rwb)
    mapper.SetScalarModeToUsePointData()
    mapper.UseLookupTableScalarRangeOn()
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    prop = actor.GetProperty()
    prop.SetInterpolationToPhong()
    prop.SetAmbient(0.35)
    prop.SetDiffuse(0.65)
    prop.SetSpecular(0.35)
    prop.SetSpecularPower(32)

    renderer = vtk.vtkRenderer()
    renderer.AddActor(actor)
    renderer.SetBackground(*BACKGROUND)
    eye, target, up = framing_camera(density, dims, spacing, 20.0, 25.0, args.fov)
    if args.eye is not None and args.target is not None:
        eye, target, up = args.eye, args.target, args.up
    camera = renderer.GetActiveCamera()
    camera.SetPosition(*eye)
    camera.SetFocalPoint(*target)
    camera.SetViewUp(*up)
    camera.SetViewAngle(args.fov)  # vertical, as hvcast's
    renderer.ResetCameraClippingRange()
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(8)
    window.AddRenderer(renderer)
    window.SetSize(width, height)
    window.Render()

    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.ReadFrontBufferOff()
    grab.Update()
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(args.out)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    triangles = coloured.GetOutput().GetNumberOfCells()
    print(f"{args.out}: {width}x{height}, {triangles} triangles at {ISOVALUE} e/bohr^3")


if __name__ == "__main__":
    main()
