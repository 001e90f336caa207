#!/usr/bin/python3
"""The density on a grid: hvcast-fields against psi4's cubeprop for the same wavefunction and the
same grid, timed in the same run (issue 36's CPU goal: no slower than cubeprop).

For each case: psi4 (Debian's 1.3.2) runs the SCF, writes a Molden file, then cubeprop's density
is timed on a grid of SPACING bohr; hvcast-fields evaluates the density from the Molden file on
that cube's grid (--like), timed as a whole process (reading, evaluating, writing), and the two
are compared point by point where the density is above 1e-4.

  scripts/bench-fields.py [--spacing 0.1] [--threads N] [--bin build]
"""
import argparse
import gzip
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, "/usr/lib/x86_64-linux-gnu")  # Debian installs psi4's module here
import psi4  # noqa: E402

CASES = [
    ("water RHF/cc-pVDZ", "O 0 0 0\nH 0 0.757 0.587\nH 0 -0.757 0.587", "cc-pvdz", 1),
    ("HCN RHF/cc-pVTZ", "H 0 0 -1.0640\nC 0 0 0\nN 0 0 1.1560", "cc-pvtz", 1),
    ("HF RHF/cc-pVQZ", "F 0 0 0\nH 0 0 0.917", "cc-pvqz", 1),
]


def cube_values(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        lines = f.read().split("\n")
    natoms = abs(int(lines[2].split()[0]))
    return [float(x) for line in lines[6 + natoms:] for x in line.split()]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--spacing", type=float, default=0.1)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--bin", default="build")
    args = ap.parse_args()
    tool = os.path.join(args.bin, "core", "tools", "hvcast-fields")
    if not os.path.exists(tool):
        tool = os.path.join(args.bin, "hvcast-fields")
    psi4.core.set_output_file(os.path.join(tempfile.gettempdir(), "hvcast-bench-fields.log"), False)
    if args.threads:
        psi4.set_num_threads(args.threads)
    print(f"== density on a {args.spacing} bohr grid, {psi4.core.get_num_threads()} psi4 threads")
    for name, atoms, basis, multiplicity in CASES:
        tmp = tempfile.mkdtemp(prefix="hvcast-bench-fields-")
        psi4.core.clean()
        psi4.core.clean_options()
        mol = psi4.geometry(f"0 {multiplicity}\n{atoms}\nsymmetry c1\nno_reorient\nno_com\n")
        psi4.set_options({"basis": basis, "scf_type": "pk", "cubeprop_tasks": ["density"],
                          "cubeprop_filepath": tmp, "cubic_grid_spacing": [args.spacing] * 3,
                          "cubic_grid_overage": [4.0, 4.0, 4.0]})
        _, wfn = psi4.energy("scf", molecule=mol, return_wfn=True)
        molden = os.path.join(tmp, "wfn.molden")
        psi4.molden(wfn, molden)
        t0 = time.perf_counter()
        psi4.cubeprop(wfn)
        psi4_s = time.perf_counter() - t0
        ours_cube = os.path.join(tmp, "ours.cube")
        command = [tool, molden, "--like", os.path.join(tmp, "Dt.cube"), "--out", ours_cube]
        if args.threads:
            command += ["--threads", str(args.threads)]
        t0 = time.perf_counter()
        done = subprocess.run(command, capture_output=True, text=True)
        ours_s = time.perf_counter() - t0
        if done.returncode != 0:
            sys.exit(done.stderr)
        theirs, ours = cube_values(os.path.join(tmp, "Dt.cube")), cube_values(ours_cube)
        worst = max((abs(a - b) / b for a, b in zip(ours, theirs) if b > 1e-4), default=0)
        print(f"{name}: {len(theirs)} points; psi4 cubeprop {psi4_s:.2f} s, hvcast-fields "
              f"{ours_s:.2f} s = {ours_s / psi4_s:.2f}x psi4's time; largest relative difference "
              f"{worst:.1e} where the density is above 1e-4")


if __name__ == "__main__":
    main()
