#!/usr/bin/python3
"""Regenerate the built-in HCN -> HNC reaction path with psi4.

Level of theory: B3LYP/6-31G** (RKS, density-fitted SCF; the ESP uses psi4's
own density fitting in cubeprop). The path is a relaxed scan over the H-C-N
bend angle theta from 180 degrees (HCN) to 0 degrees (HNC): the two ends are
free optimisations, the points between are optimised with the bend frozen,
and the transition state is located with a TS optimisation started from the
highest scan point. Each frame is then aligned (C at the origin, N on +x, H in
the xy plane, y >= 0) and shifted so that its atoms' bounding box is centred
on the origin. psi4 sizes its cube grid from that box plus an overage, so
choosing the overage per frame gives every frame the identical grid (origin,
spacing, counts): the frames can be interpolated without resampling.

Writes, per frame, <name>.density.cube.gz (total density Dt, e/bohr^3) and
<name>.esp.cube.gz (electrostatic potential, hartree/e), plus path.json with
the frame list, reaction coordinates and energies.

Usage: data/scripts/make_hcn_hnc.py [--out DIR] [--spacing BOHR] [--threads N]
Needs Debian's psi4 package (apt-get install psi4).
"""

import argparse
import gzip
import json
import math
import os
import shutil
import sys
import tempfile

sys.path.insert(0, "/usr/lib/x86_64-linux-gnu")  # Debian installs psi4's module here
import numpy as np  # noqa: E402
import psi4  # noqa: E402

METHOD = "b3lyp"
BASIS = "6-31G**"
SCAN_ANGLES = [160, 140, 120, 100, 80, 60, 40, 20]
# Fixed box (bohr): half-widths chosen so the 0.001 au density isosurface of
# every frame lies well inside it.
BOX_HALF_WIDTH = (7.0, 6.0, 5.5)


def molecule_from_bohr(xyz):
    lines = ["units bohr", "no_com", "no_reorient", "symmetry c1", "0 1"]
    for sym, p in zip(("H", "C", "N"), xyz):
        lines.append(f"{sym} {p[0]:.10f} {p[1]:.10f} {p[2]:.10f}")
    return psi4.geometry("\n".join(lines))


def start_geometry(theta_deg):
    """A reasonable guess in bohr: C at 0, N on +x, H at the given H-C-N angle."""
    cn = 2.19
    if theta_deg <= 0.0:  # HNC: H beyond N
        return np.array([[cn + 1.88, 0.0, 0.0], [0.0, 0.0, 0.0], [cn, 0.0, 0.0]])
    t = math.radians(theta_deg)
    ch = 2.02 + 0.8 * (1.0 - theta_deg / 180.0)
    return np.array([[ch * math.cos(t), ch * math.sin(t), 0.0], [0.0, 0.0, 0.0], [cn, 0.0, 0.0]])


def align(xyz):
    """C at origin, N on +x, H in the xy plane with y >= 0, then centre the box."""
    h, c, n = xyz
    ex = (n - c) / np.linalg.norm(n - c)
    v = h - c - np.dot(h - c, ex) * ex
    if np.linalg.norm(v) < 1e-8:
        v = np.array([0.0, 1.0, 0.0]) - np.dot([0.0, 1.0, 0.0], ex) * ex
    ey = v / np.linalg.norm(v)
    ez = np.cross(ex, ey)
    rot = np.array([ex, ey, ez])
    local = (xyz - c) @ rot.T
    local[:, 2] = 0.0
    centre = 0.5 * (local.min(axis=0) + local.max(axis=0))
    return local - centre


def hcn_angle_deg(xyz):
    h, c, n = xyz
    a, b = h - c, n - c
    cosv = np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return math.degrees(math.acos(max(-1.0, min(1.0, cosv))))


def optimise(theta_deg, xyz=None, frozen=True, ts=False):
    psi4.core.clean()
    psi4.core.clean_options()
    set_common_options()
    opts = {"geom_maxiter": 80}
    if frozen:
        opts["frozen_bend"] = "1 2 3"
    if ts:
        opts.update({"opt_type": "ts", "full_hess_every": 0})
    psi4.set_options(opts)
    mol = molecule_from_bohr(start_geometry(theta_deg) if xyz is None else xyz)
    energy = psi4.optimize(METHOD, molecule=mol)
    return float(energy), np.array(mol.geometry().np)


def set_common_options():
    psi4.set_options({"basis": BASIS, "reference": "rks", "scf_type": "df", "e_convergence": 1e-8,
                      "d_convergence": 1e-8})


def write_cubes(name, xyz, spacing, outdir):
    psi4.core.clean()
    psi4.core.clean_options()
    set_common_options()
    mol = molecule_from_bohr(xyz)
    extent = xyz.max(axis=0) - xyz.min(axis=0)
    counts = [int(round(2.0 * w / spacing)) for w in BOX_HALF_WIDTH]
    # psi4: N = ceil((extent + 2 L) / D); make extent + 2 L a little less than N D.
    overage = [0.5 * (n * spacing - 0.5 * spacing - e) for n, e in zip(counts, extent)]
    if min(overage) <= 0.0:
        raise SystemExit(f"{name}: the molecule does not fit the fixed box; widen BOX_HALF_WIDTH")
    tmp = tempfile.mkdtemp(prefix="hvcast-cube-")
    psi4.set_options({"cubeprop_tasks": ["density", "esp"], "cubeprop_filepath": tmp,
                      "cubic_grid_spacing": [spacing] * 3, "cubic_grid_overage": overage})
    energy, wfn = psi4.energy(METHOD, molecule=mol, return_wfn=True)
    psi4.cubeprop(wfn)
    for src, kind in (("Dt.cube", "density"), ("ESP.cube", "esp")):
        with open(os.path.join(tmp, src), "rb") as f_in:
            with gzip.GzipFile(os.path.join(outdir, f"{name}.{kind}.cube.gz"), "wb", mtime=0) as f_out:
                shutil.copyfileobj(f_in, f_out)
    shutil.rmtree(tmp)
    return float(energy)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "hcn-hnc"))
    ap.add_argument("--spacing", type=float, default=0.25, help="grid spacing in bohr (0.25 is the shipped copy)")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    args.out = os.path.abspath(args.out)
    os.makedirs(args.out, exist_ok=True)
    workdir = tempfile.mkdtemp(prefix="hvcast-psi4-")
    os.chdir(workdir)  # psi4 leaves scratch files (timer.dat, hessians) in the working folder
    psi4.set_memory("2 GB")
    psi4.set_num_threads(args.threads)
    psi4.core.set_output_file(os.path.join(workdir, "psi4.log"), False)

    points = []  # (theta, energy, xyz, label)
    e, xyz = optimise(180.0, xyz=start_geometry(179.0), frozen=False)
    points.append((180.0, e, xyz, "hcn"))
    for theta in SCAN_ANGLES:
        e, xyz = optimise(theta)
        points.append((theta, e, xyz, f"scan{theta:03d}"))
        print(f"theta {theta:5.1f}  E {e:.8f}", flush=True)
    e, xyz = optimise(0.0, frozen=False)
    points.append((hcn_angle_deg(xyz), e, xyz, "hnc"))

    top = max(points[1:-1], key=lambda p: p[1])
    e, xyz = optimise(top[0], xyz=top[2], frozen=False, ts=True)
    points.append((hcn_angle_deg(xyz), e, xyz, "ts"))
    points.sort(key=lambda p: -p[0])

    frames = []
    for i, (theta, _, xyz, label) in enumerate(points):
        aligned = align(xyz)
        name = f"frame{i:02d}-{label}"
        energy = write_cubes(name, aligned, args.spacing, args.out)
        angle = hcn_angle_deg(aligned)
        frames.append({"name": name, "label": label, "note": f"H-C-N angle {angle:.2f} deg",
                       "reaction_coordinate": round((180.0 - angle) / 180.0, 6),
                       "energy_hartree": energy, "density": f"{name}.density.cube.gz",
                       "esp": f"{name}.esp.cube.gz"})
        print(f"{name}: theta {angle:.2f}  E {energy:.8f}", flush=True)

    meta = {"method": METHOD, "basis": BASIS, "program": f"psi4 {psi4.__version__}", "spacing_bohr": args.spacing,
            "reaction_coordinate": "(180 - angle(H-C-N)) / 180, 0 = HCN, 1 = HNC", "frames": frames}
    with open(os.path.join(args.out, "path.json"), "w") as f:
        json.dump(meta, f, indent=2)
        f.write("\n")
    shutil.copy(os.path.join(workdir, "psi4.log"), os.path.join(args.out, "psi4.log"))
    shutil.rmtree(workdir)


if __name__ == "__main__":
    main()
