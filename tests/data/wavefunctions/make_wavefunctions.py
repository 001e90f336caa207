#!/usr/bin/python3
"""Writes the wavefunction readers' test data (tests/data/wavefunctions/) with Debian's psi4
1.3.2: each calculation as Molden (psi4.molden) and as a formatted checkpoint (psi4.fchk), so
that the two readers can be held to the same molecule, basis and orbitals.

  water-ccpvdz     RHF/cc-pVDZ, spherical d (psi4's default for Dunning sets)
  water-631gs      RHF/6-31G*, Cartesian d (psi4's default for Pople sets)
  oh-uhf-ccpvdz    UHF/cc-pVDZ of the OH radical: an open shell, alpha and beta orbitals
  hf-ccpvqz        RHF/cc-pVQZ of hydrogen fluoride: f and g functions on F

Beside each, psi4's ESP at 200 points (oeprop's GRID_ESP, exact one-electron integrals:
NAME.esp-points.txt, x y z in bohr and V in hartree/e, points 1.5 to 6 bohr from an atom), and
psi4's own density on a grid (cubeprop's Dt, NAME.density.cube.gz, a 0.3 bohr
grid 2 bohr beyond the atoms) as the reference the evaluated density is held to.

Run: python3 tests/data/wavefunctions/make_wavefunctions.py (needs psi4).
"""
import gzip
import os
import random
import shutil
import sys
import tempfile

sys.path.insert(0, "/usr/lib/x86_64-linux-gnu")  # Debian installs psi4's module here
import psi4  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

WATER = "O 0.0 0.0 0.0\nH 0.0 0.757 0.587\nH 0.0 -0.757 0.587"
CASES = [
    ("water-ccpvdz", WATER, 0, 1, "cc-pvdz", "rhf"),
    ("water-631gs", WATER, 0, 1, "6-31g*", "rhf"),
    ("oh-uhf-ccpvdz", "O 0.0 0.0 0.0\nH 0.0 0.0 0.97", 0, 2, "cc-pvdz", "uhf"),
    ("hf-ccpvqz", "F 0.0 0.0 0.0\nH 0.0 0.0 0.917", 0, 1, "cc-pvqz", "rhf"),
]

def write_esp_points(name, wfn):
    mol = wfn.molecule()
    atoms = [(mol.x(a), mol.y(a), mol.z(a)) for a in range(mol.natom())]  # bohr
    rng = random.Random(7)
    points = []
    while len(points) < 200:
        ax, ay, az = atoms[rng.randrange(len(atoms))]
        d = [rng.gauss(0, 1) for _ in range(3)]
        n = sum(x * x for x in d) ** 0.5
        r = rng.uniform(1.5, 6.0)
        p = (ax + r * d[0] / n, ay + r * d[1] / n, az + r * d[2] / n)
        if all(sum((p[k] - a[k]) ** 2 for k in range(3)) ** 0.5 > 1.0 for a in atoms):
            points.append(p)
    cwd = os.getcwd()
    tmp = tempfile.mkdtemp(prefix="hvcast-esp-")
    os.chdir(tmp)
    bohr = psi4.constants.bohr2angstroms
    with open("grid.dat", "w") as f:  # GRID_ESP reads angstrom
        for p in points:
            f.write(f"{p[0] * bohr:.12f} {p[1] * bohr:.12f} {p[2] * bohr:.12f}\n")
    psi4.oeprop(wfn, "GRID_ESP")
    with open("grid_esp.dat") as f:
        values = [float(line) for line in f if line.strip()]
    os.chdir(cwd)
    shutil.rmtree(tmp)
    with open(os.path.join(HERE, f"{name}.esp-points.txt"), "w") as f:
        f.write("# x y z (bohr), ESP (hartree/e) by psi4 oeprop GRID_ESP\n")
        for p, v in zip(points, values):
            f.write(f"{p[0]:.12f} {p[1]:.12f} {p[2]:.12f} {v:.10f}\n")


if __name__ == "__main__":
    psi4.core.set_output_file(os.path.join(tempfile.gettempdir(), "hvcast-wavefunctions.log"),
                              False)
    for name, atoms, charge, multiplicity, basis, reference in CASES:
        psi4.core.clean()
        psi4.core.clean_options()
        mol = psi4.geometry(f"{charge} {multiplicity}\n{atoms}\nsymmetry c1\n")
        tmp = tempfile.mkdtemp(prefix="hvcast-wfn-")
        psi4.set_options({"basis": basis, "reference": reference, "scf_type": "pk",
                          "cubeprop_tasks": ["density"], "cubeprop_filepath": tmp,
                          "cubic_grid_spacing": [0.3, 0.3, 0.3],
                          "cubic_grid_overage": [2.0, 2.0, 2.0]})
        _, wfn = psi4.energy("scf", molecule=mol, return_wfn=True)
        psi4.molden(wfn, os.path.join(HERE, f"{name}.molden"))
        psi4.fchk(wfn, os.path.join(HERE, f"{name}.fchk"))
        psi4.cubeprop(wfn)
        write_esp_points(name, wfn)
        with open(os.path.join(tmp, "Dt.cube"), "rb") as f_in:
            with gzip.GzipFile(os.path.join(HERE, f"{name}.density.cube.gz"), "wb",
                               mtime=0) as f_out:
                shutil.copyfileobj(f_in, f_out)
        shutil.rmtree(tmp)
