#!/usr/bin/python3
"""Writes the uploads tests' data (tests/data/uploads/): cubes as two other programs write them,
on purpose unlike the built-in HCN -> HNC path.

psi4-water/: water with one O-H bond stretched along four frames (psi4 1.3.2, Debian's package,
  HF/6-31G*), each frame's density and ESP cube from cubeprop on psi4's own box around that
  geometry (so every frame has another grid), gzip-compressed, named so that sorting by name is
  NOT the path order; path.xyz holds the four geometries in path order (angstrom).
nwchem-hf/: one frame of hydrogen fluoride from NWChem's dplot (total density only, Gaussian
  cube layout, angstrom box): the density-only, one-frame case.

Run from anywhere: python3 tests/data/uploads/make_upload_data.py (needs psi4 and nwchem).
"""
import gzip
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, "/usr/lib/x86_64-linux-gnu")  # Debian installs psi4's module here

HERE = os.path.dirname(os.path.abspath(__file__))

# O-H1 in angstrom along the path; O-H2 0.96, H-O-H 104.5 degrees.
STRETCH = [0.96, 1.15, 1.35, 1.60]
NAMES = ["w-start", "c-early", "b-late", "a-far"]  # sorted by name: the reverse of the path


def water_xyz(r1):
    import math

    a = math.radians(104.5)
    return [("O", 0.0, 0.0, 0.0), ("H", r1, 0.0, 0.0),
            ("H", 0.96 * math.cos(a), 0.96 * math.sin(a), 0.0)]


def psi4_water(out):
    import psi4

    psi4.core.set_output_file(os.path.join(tempfile.gettempdir(), "hvcast-psi4.log"), False)
    os.makedirs(out, exist_ok=True)
    xyz_frames = []
    for name, r1 in zip(NAMES, STRETCH):
        atoms = water_xyz(r1)
        xyz_frames.append(atoms)
        psi4.core.clean()
        psi4.core.clean_options()
        geometry = "\n".join(f"{e} {x:.6f} {y:.6f} {z:.6f}" for e, x, y, z in atoms)
        mol = psi4.geometry(geometry + "\nsymmetry c1\nno_reorient\nno_com\n")
        tmp = tempfile.mkdtemp(prefix="hvcast-upload-")
        psi4.set_options({"basis": "6-31G*", "scf_type": "df", "reference": "rhf",
                          "cubeprop_tasks": ["density", "esp"], "cubeprop_filepath": tmp,
                          "cubic_grid_spacing": [0.5, 0.5, 0.5],
                          "cubic_grid_overage": [4.5, 4.5, 4.5]})
        _, wfn = psi4.energy("scf", molecule=mol, return_wfn=True)
        psi4.cubeprop(wfn)
        for src, kind in (("Dt.cube", "density"), ("ESP.cube", "esp")):
            with open(os.path.join(tmp, src), "rb") as f_in:
                with gzip.GzipFile(os.path.join(out, f"{name}.{kind}.cube.gz"), "wb",
                                   mtime=0) as f_out:
                    shutil.copyfileobj(f_in, f_out)
        shutil.rmtree(tmp)
    with open(os.path.join(out, "path.xyz"), "w") as f:
        for name, atoms in zip(NAMES, xyz_frames):
            f.write(f"{len(atoms)}\n{name}\n")
            for e, x, y, z in atoms:
                f.write(f"{e} {x:.6f} {y:.6f} {z:.6f}\n")


NWCHEM_INPUT = """start hf
title "hydrogen fluoride"
geometry units angstrom noautosym
  F 0.0 0.0 0.0
  H 0.0 0.0 0.917
end
basis
  * library 6-31g*
end
scf
  rhf
end
task scf
dplot
  TITLE hydrogen_fluoride
  vectors hf.movecs
  LimitXYZ
  -3.0 3.0 24
  -3.0 3.0 24
  -3.0 3.9 27
  spin total
  gaussian
  output hf-total.cube
end
task dplot
"""


def nwchem_hf(out):
    os.makedirs(out, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="hvcast-nwchem-")
    with open(os.path.join(tmp, "hf.nw"), "w") as f:
        f.write(NWCHEM_INPUT)
    subprocess.run(["nwchem", "hf.nw"], cwd=tmp, check=True, stdout=subprocess.DEVNULL)
    shutil.copy(os.path.join(tmp, "hf-total.cube"), os.path.join(out, "hf-total.cube"))
    shutil.rmtree(tmp)


if __name__ == "__main__":
    psi4_water(os.path.join(HERE, "psi4-water"))
    nwchem_hf(os.path.join(HERE, "nwchem-hf"))
