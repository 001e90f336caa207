#!/usr/bin/python3
"""VTK at its own work, for scale against hvcast's CPU backend (docs/render.md).

Renders the built-in transition-state density (data/hcn-hnc/frame06-ts.density.cube.gz) with
VTK's vtkFixedPointVolumeRayCastMapper: density only, emission-absorption with shading, sample
distance 0.5 voxel, 640x480, 2 threads, the camera orbiting; prints the time per frame (wall and
process CPU). The hvcast side of the comparison is
    hvcast-bench render --backend cpu --effects ea,shading --step 0.5 --time 0.6
Needs python3-vtk9 and a display (xvfb-run); neither is part of the build or the tests.
    xvfb-run -a /usr/bin/python3 scripts/bench-vtk.py [--frames N] [--threads T]
"""
import argparse
import gzip
import os
import shutil
import tempfile
import time

import vtk

parser = argparse.ArgumentParser()
parser.add_argument("--frames", type=int, default=20)
parser.add_argument("--threads", type=int, default=2)
parser.add_argument("--size", default="640x480")
args = parser.parse_args()
width, height = (int(v) for v in args.size.split("x"))

here = os.path.dirname(os.path.abspath(__file__))
cube_gz = os.path.join(here, "..", "data", "hcn-hnc", "frame06-ts.density.cube.gz")
tmp = tempfile.mkdtemp()
cube = os.path.join(tmp, "ts.cube")
with gzip.open(cube_gz, "rb") as src, open(cube, "wb") as dst:
    shutil.copyfileobj(src, dst)

reader = vtk.vtkGaussianCubeReader()
reader.SetFileName(cube)
reader.Update()
grid = reader.GetGridOutput()
dims = grid.GetDimensions()
spacing = grid.GetSpacing()

# Density shell around the 0.001 au isosurface, opaque as hvcast's transfer function is.
opacity = vtk.vtkPiecewiseFunction()
for value, alpha in [(0.0, 0.0), (0.0005, 0.0), (0.001, 0.25), (0.02, 0.15), (1.0, 0.05), (100.0, 0.05)]:
    opacity.AddPoint(value, alpha)
colour = vtk.vtkColorTransferFunction()
colour.AddRGBPoint(0.0, 0.9, 0.9, 0.9)
colour.AddRGBPoint(100.0, 0.9, 0.9, 0.9)
prop = vtk.vtkVolumeProperty()
prop.SetScalarOpacity(opacity)
prop.SetColor(colour)
prop.ShadeOn()
prop.SetAmbient(0.35)
prop.SetDiffuse(0.65)
prop.SetSpecular(0.35)
prop.SetSpecularPower(32)
prop.SetInterpolationTypeToLinear()

mapper = vtk.vtkFixedPointVolumeRayCastMapper()
mapper.SetInputData(grid)
mapper.SetNumberOfThreads(args.threads)
mapper.AutoAdjustSampleDistancesOff()
mapper.SetSampleDistance(0.5 * min(spacing))
mapper.SetImageSampleDistance(1.0)
volume = vtk.vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)

renderer = vtk.vtkRenderer()
renderer.AddVolume(volume)
renderer.SetBackground(0.06, 0.06, 0.08)
window = vtk.vtkRenderWindow()
window.SetOffScreenRendering(1)
window.AddRenderer(renderer)
window.SetSize(width, height)
renderer.ResetCamera()
camera = renderer.GetActiveCamera()
camera.Elevation(25)
window.Render()  # warm-up: builds the mapper's tables

walls, cpus = [], []
for _ in range(args.frames):
    camera.Azimuth(3)
    w0, c0 = time.perf_counter(), time.process_time()
    window.Render()
    walls.append(1000 * (time.perf_counter() - w0))
    cpus.append(1000 * (time.process_time() - c0))
walls.sort()
cpus.sort()
print("== VTK %s vtkFixedPointVolumeRayCastMapper, %d threads, %dx%d, TS density %dx%dx%d, "
      "sample distance 0.5 voxel, EA with shading" % (vtk.vtkVersion.GetVTKVersion(), args.threads,
                                                      width, height, *dims))
print("per frame: wall %.1f ms (%.1f..%.1f), CPU %.1f ms; %.1f fps" %
      (walls[len(walls) // 2], walls[0], walls[-1], cpus[len(cpus) // 2], 1000 / walls[len(walls) // 2]))
shutil.rmtree(tmp)
