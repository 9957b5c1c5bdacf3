#!/usr/bin/python3
"""The golden files against what they should be, computed without tec: a golden file is a
snapshot of the tools, so a regeneration that bakes a bug in would pass tec-diff; these checks
would not. Each golden file is held to something independent where one exists:

  synth_sphere.h5        the points on the sphere of radius 0.05, the normals radial
  laplace_bowl.h5        C symmetric with constants in its kernel and no positive off-diagonal,
                         M positive, the hemisphere's area (2 pi R^2, the capture's noise adding
                         under 6 %)
  laplace_bowl_compat.h5 the reference package's operator on the same points (robust_laplacian,
                         from --peer), entry by entry
  eigs_bowl.h5           scipy's eigsh on the stored C and M (a different solver), the vectors
                         M-orthonormal with the residuals recomputed here, and the hemisphere's
                         Neumann spectrum: lambda_l = l(l+1)/R^2 with l+1 modes each (l+m even),
                         as ratios to lambda_1 within 4 %
  target_bowl.h5         a distribution: p >= 0, sum p = 1
  cover_bowl.h5          the final epsilon is ||max(p - c, 0)||_2 / sum p of the stored p and c,
                         c a distribution, epsilon_normalized = epsilon / epsilon_0, t = step x dt
  info_pyramid.json      the pyramid's 5 vertices, 4 triangles and bounding box
  synth_torus.csv        the points on the torus of radii 0.05 and 0.02, the normals off its tube
  synth_cup.ply          the side of the cylinder of radius 0.05 and height 0.1 that a camera
                         looking along -x sees (noise 0.5 mm, 1 % outliers)
  synth_plate.ply        the square of side 0.2 in the plane z = 0
  synth_bowl_summary     the analytic spectrum listed: l(l+1)/R^2 with l+1 modes each, area 2 pi R^2
  pyramid_mesh.h5        the OBJ's five vertices and four triangles
  laplace_pyramid.h5     symmetric, constants in its kernel, sum M = the pyramid's area (sqrt 2)

Usage: anchors.py GOLDEN_DIR                          every anchor but the reference operator's
       anchors.py GOLDEN_DIR --peer ../shared/peer    laplace_bowl_compat against the reference
Exit 0 ok, 1 a check failed, 77 skipped (no numpy/scipy/h5py; with --peer, no peer).
"""
import argparse
import json
import os
import sys

try:
    import h5py
    import numpy as np
    import scipy.sparse as sp
    import scipy.sparse.linalg as spl
except ImportError as e:
    print(f"anchors: skipped: {e}")
    sys.exit(77)

failures = []


def check(ok, what):
    print(("ok      " if ok else "FAILED  ") + what)
    if not ok:
        failures.append(what)


def csc(group):
    n = int(group.attrs["shape"][0])
    return sp.csc_matrix((group["data"][...], group["indices"][...], group["indptr"][...]), shape=(n, n))


def sphere(d):
    with h5py.File(os.path.join(d, "synth_sphere.h5"), "r") as f:
        p, n = f["/points"][...], f["/normals"][...]
    r = np.linalg.norm(p, axis=1)
    check(len(p) == 500 and np.abs(r - 0.05).max() < 1e-12, f"synth_sphere: 500 points at radius 0.05 (worst {np.abs(r - 0.05).max():.1e})")
    check(np.abs((n * p).sum(1) / r - 1).max() < 1e-9, "synth_sphere: the normals radial and outward")


def laplacian(d):
    with h5py.File(os.path.join(d, "laplace_bowl.h5"), "r") as f:
        C, M = csc(f["/laplacian/C"]), f["/laplacian/M"][...]
    scale = abs(C.diagonal()).max()
    check(abs(C - C.T).max() <= 1e-12 * scale, "laplace_bowl: C symmetric")
    check(np.abs(C @ np.ones(C.shape[0])).max() <= 1e-10 * scale, "laplace_bowl: C 1 = 0")
    off = C - sp.diags(C.diagonal())
    check(off.max() <= 1e-12 * scale, "laplace_bowl: no positive off-diagonal (intrinsic Delaunay weights)")
    area = 2 * np.pi * 0.05**2
    check((M > 0).all() and 1 <= M.sum() / area < 1.06, f"laplace_bowl: sum M {M.sum():.5f} within 6 % above the hemisphere's {area:.5f}")


def compat(d, peer):
    if not peer or not os.path.exists(os.path.join(peer, "robust_laplacian")):
        print("skipped: laplace_bowl_compat has no peer (--peer) to be held to")
        sys.exit(77)
    sys.path.insert(0, peer)
    try:
        import robust_laplacian
    except ImportError as e:
        print(f"skipped: laplace_bowl_compat: the peer does not import ({e})")
        sys.exit(77)
    with h5py.File(os.path.join(d, "laplace_bowl_compat.h5"), "r") as f:
        P, C, M = f["/points"][...], csc(f["/laplacian/C"]), f["/laplacian/M"][...]
        k = int(f["/laplacian"].attrs["n_neighbors"])
    Cr, Mr = robust_laplacian.point_cloud_laplacian(P, n_neighbors=k)
    Mr = Mr.diagonal()
    scale = abs(Cr.diagonal()).max()
    check(abs(C - Cr).max() <= 1e-10 * scale, f"laplace_bowl_compat: C is robust_laplacian's (worst {abs(C - Cr).max() / scale:.1e} of max|C|)")
    check(np.abs(M - Mr).max() <= 1e-10 * Mr.max(), "laplace_bowl_compat: M is robust_laplacian's")


def eigs(d):
    with h5py.File(os.path.join(d, "eigs_bowl.h5"), "r") as f:
        C, M = csc(f["/laplacian/C"]), f["/laplacian/M"][...]
        lam, Phi = f["/eigs/values"][...], f["/eigs/vectors"][...]
    k = len(lam)
    check((np.diff(lam) >= 0).all(), "eigs_bowl: ascending")
    G = Phi.T @ (M[:, None] * Phi)
    check(np.abs(G - np.eye(k)).max() < 1e-9, f"eigs_bowl: M-orthonormal (worst {np.abs(G - np.eye(k)).max():.1e})")
    res = np.linalg.norm(C @ Phi - (M[:, None] * Phi) * lam, axis=0) / np.maximum(np.linalg.norm(M[:, None] * Phi, axis=0), 1e-300)
    check((res <= 1e-9 * lam.max()).all(), f"eigs_bowl: residuals recomputed, at most {res.max():.1e} (1e-9 of lambda_max)")
    # scipy's shift-invert Lanczos (ARPACK) on the same pencil, shifted just below zero.
    ref = np.sort(spl.eigsh(C, k=k, M=sp.diags(M), sigma=-1e-3 * lam[1], which="LM", tol=1e-12)[0])
    rel = np.abs(lam[1:] - ref[1:]) / ref[1:]
    check(rel.max() < 1e-9 and abs(lam[0]) < 1e-8 * lam[1], f"eigs_bowl: scipy's eigsh gives the same eigenvalues (worst {rel.max():.1e} relative)")
    # The hemisphere with a free rim: l(l+1)/R^2, l+1 modes each (even under z -> -z).
    want = [l * (l + 1) / 2 for l in range(1, 6) for _ in range(l + 1)][: k - 1]
    ratio = lam[1:] / lam[1]
    check((np.abs(ratio / want - 1) < 0.04).all(),
          f"eigs_bowl: lambda / lambda_1 the hemisphere's 1,1, 3x3, 6x4, 10x5, 15x6 within 4 % (worst {np.abs(ratio / want - 1).max():.3f})")


def target(d):
    with h5py.File(os.path.join(d, "target_bowl.h5"), "r") as f:
        p = f["/target/p"][...]
    check((p >= 0).all() and abs(p.sum() - 1) < 1e-12, "target_bowl: p >= 0, sum p = 1")


def cover(d):
    with h5py.File(os.path.join(d, "cover_bowl.h5"), "r") as f:
        p, c = f["/target/p"][...], f["/cover/c"][...]
        eps, norm, t = f["/cover/epsilon"][...], f["/cover/epsilon_normalized"][...], f["/cover/t"][...]
        dt = float(f["/cover"].attrs["dt"])
    e = np.linalg.norm(np.maximum(p - c, 0)) / p.sum()
    check(abs(e - eps[-1]) <= 1e-12 * e, f"cover_bowl: final epsilon = ||max(p - c, 0)|| / sum p ({e:.6g})")
    check((c >= 0).all() and abs(c.sum() - 1) < 1e-12, "cover_bowl: c >= 0, sum c = 1")
    check(np.abs(norm - eps / eps[0]).max() < 1e-15, "cover_bowl: epsilon_normalized = epsilon / epsilon_0")
    check(np.array_equal(t, np.arange(len(t)) * dt), "cover_bowl: t = step x dt")


def info(d):
    j = json.load(open(os.path.join(d, "info_pyramid.json")))
    check(j["points"] == 5 and j["faces"] == 4 and j["bbox"] == {"min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.5]},
          "info_pyramid: 5 vertices, 4 triangles, bounding box [0,0,0]..[1,1,0.5]")


def read_ply(path):
    """The vertices of a PLY file (ascii or binary little endian) as a dict of columns."""
    raw = open(path, "rb").read()
    end = raw.index(b"end_header\n") + len(b"end_header\n")
    header = raw[:end].decode().splitlines()
    fmt = header[1].split()[1]
    n = next(int(l.split()[2]) for l in header if l.startswith("element vertex"))
    types = {"double": "<f8", "float": "<f4", "uchar": "u1", "int": "<i4", "uint": "<u4"}
    props = [(l.split()[2], types[l.split()[1]]) for l in header if l.startswith("property")]
    if fmt == "ascii":
        rows = np.array([[float(v) for v in line.split()] for line in raw[end:].decode().splitlines()[:n]])
        return {name: rows[:, i] for i, (name, _) in enumerate(props)}
    data = np.frombuffer(raw[end:], dtype=np.dtype(props), count=n)
    return {name: data[name].astype(float) for name, _ in props}


def synth(d):
    t = np.loadtxt(os.path.join(d, "synth_torus.csv"), delimiter=",", skiprows=1)
    x, n = t[:, :3], t[:, 3:6]
    ring = np.hypot(x[:, 0], x[:, 1])
    tube = np.hypot(ring - 0.05, x[:, 2])
    check(len(t) >= 290 and np.abs(tube - 0.02).max() < 1e-12, f"synth_torus: {len(t)} points (of 300 asked, on a regular grid) on the torus of radii 0.05, 0.02")
    centre = np.stack([x[:, 0] * 0.05 / ring, x[:, 1] * 0.05 / ring, 0 * ring], axis=1)
    check(np.abs(np.sum(n * (x - centre), 1) / 0.02 - 1).max() < 1e-9, "synth_torus: the normals point off the tube")
    c = read_ply(os.path.join(d, "synth_cup.ply"))
    r = np.hypot(c["x"], c["y"])
    on = np.abs(r - 0.05) < 0.002  # 4 noise deviations
    check(on.mean() >= 0.98 and len(r) == 808, f"synth_cup: {on.mean():.3f} of 808 points within 2 mm of the radius-0.05 cylinder (1 % outliers)")
    check((c["x"][on] >= -1e-3).mean() > 0.99 and np.abs(c["z"][on] - 0.05).max() <= 0.05 + 2e-3,
          "synth_cup: the side a camera looking along -x sees (x >= 0), height 0.1")
    q = read_ply(os.path.join(d, "synth_plate.ply"))
    check(len(q["x"]) == 400 and np.abs(q["z"]).max() == 0 and max(np.abs(q["x"]).max(), np.abs(q["y"]).max()) <= 0.1,
          "synth_plate: 400 points on the square of side 0.2, z = 0")
    j = json.load(open(os.path.join(d, "synth_bowl_summary.json")))["analytic"]
    R = 0.05
    want = [l * (l + 1) / R**2 for l in range(0, 5) for _ in range(l + 1)][: len(j["eigenvalues"])]
    check(np.allclose(j["eigenvalues"], want, rtol=1e-12, atol=1e-9) and abs(j["area"] - 2 * np.pi * R**2) < 1e-15,
          "synth_bowl_summary: the hemisphere's l(l+1)/R^2 (l+1 modes each) and area 2 pi R^2")


def meshes(d, root):
    obj = [l.split()[1:] for l in open(os.path.join(root, "testdata/meshes/pyramid.obj")) if l.startswith("v ")]
    want = np.array(obj, dtype=float)
    with h5py.File(os.path.join(d, "pyramid_mesh.h5"), "r") as f:
        P, F = f["/points"][...], f["/faces"][...]
    check(np.array_equal(P, want) and F.shape == (4, 3), "pyramid_mesh: the OBJ's five vertices and four triangles")
    with h5py.File(os.path.join(d, "laplace_pyramid.h5"), "r") as f:
        C, M = csc(f["/laplacian/C"]), f["/laplacian/M"][...]
    scale = abs(C.diagonal()).max()
    check(abs(C - C.T).max() <= 1e-12 * scale and np.abs(C @ np.ones(5)).max() <= 1e-12 * scale, "laplace_pyramid: C symmetric, C 1 = 0")
    check(abs(M.sum() - np.sqrt(2)) < 1e-12, f"laplace_pyramid: sum M {M.sum():.12f} = the pyramid's area sqrt 2")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("golden")
    ap.add_argument("--peer", default="", help="the reference package: check laplace_bowl_compat against it alone")
    a = ap.parse_args()
    if a.peer:  # the reference operator alone: its own ctest, skipped (77) without the peer
        compat(a.golden, a.peer)
    else:
        for f in (sphere, synth, laplacian, eigs, target, cover, info):
            f(a.golden)
        meshes(a.golden, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../.."))
    if failures:
        print(f"anchors: {len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
