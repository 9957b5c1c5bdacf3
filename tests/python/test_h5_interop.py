"""A Python user reads tec's HDF5 with h5py + scipy, and tec reads what h5py writes.

Usage: test_h5_interop.py HELPER BIN_DIR OUT_DIR   (exit 77 = skipped: no h5py/scipy)
"""
import json, os, subprocess, sys

try:
    import h5py
    import numpy as np
    import scipy.sparse as sp
except ImportError as e:
    print("skipping: %s (install python3-h5py python3-scipy)" % e)
    sys.exit(77)

helper, bindir, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
failures = []
checks = 0

def check(cond, what):
    global checks
    checks += 1
    if not cond:
        failures.append(what)
        print("FAIL:", what)

# 1. tec writes, Python reads.
a = os.path.join(out, "from_tec.h5")
subprocess.run([helper, "write", a], check=True)
with h5py.File(a, "r") as f:
    g = f["laplacian/C"]
    check(g.attrs["encoding-type"] == "csc_matrix", "encoding-type attribute")
    check(g.attrs["encoding-version"] == "0.1.0", "encoding-version attribute")
    C = sp.csc_matrix((g["data"][:], g["indices"][:], g["indptr"][:]), shape=tuple(g.attrs["shape"]))
    n = 30
    i = np.arange(n)
    off = -1.0 - 0.5 * i[:-1]
    expect = sp.diags([off, 2.0 + i, off], [-1, 0, 1], format="csc")
    check(abs(C - expect).max() == 0, "CSC matrix equals the formula")
    check(C.shape == (30, 30), "CSC shape")
    check(np.array_equal(f["laplacian/M"][:], 1.0 / (i + 1)), "M vector")
    V = f["eigs/vectors"][:]
    check(V.shape == (30, 4) and V[7, 3] == 73, "dense matrix row-major")
    X = f["cover/x"]
    check(X.shape == (7, 2, 3) and X.chunks is not None and X.maxshape[0] is None, "extendible chunked series")
    check(X[6, 1, 2] == 6 + 0.125 * 5, "series values")
    check(f.attrs["conventions"] == "tec-1", "conventions attribute is a str")
    check(json.loads(f.attrs["parameters"]) == {"n": 30}, "parameters attribute is JSON")
    check(f.attrs["history"] == "h5_interop write\n", "history attribute")

s = os.path.join(out, "synth.h5")
subprocess.run([os.path.join(bindir, "tec-synth"), "-o", s, "-n", "64", "--target", "disk"], check=True)
with h5py.File(s, "r") as f:
    p = f["points"][:]
    check(p.shape == (64, 3) and p.dtype == np.float64, "points (N,3) f8")
    check(np.allclose(np.linalg.norm(p, axis=1), 0.05), "sphere radius")
    check(f["colors"].dtype == np.uint8, "colors u1")
    check(set(np.unique(f["fields/target"][:])) <= {0.0, 1.0}, "target field")

# 2. Python writes (int64 indices, float32 vector, unsorted indices), tec reads.
b = os.path.join(out, "from_python.h5")
rng = np.random.default_rng(3)
M = sp.random(40, 25, density=0.1, random_state=4, format="csc")
M.indices = M.indices.astype(np.int64)
M.indptr = M.indptr.astype(np.int64)
v = rng.standard_normal(9).astype(np.float32)
with h5py.File(b, "w") as f:
    g = f.create_group("py/C")
    # Reverse each column's entries: scipy allows unsorted indices, tec must too.
    data, indices = M.data.copy(), M.indices.copy()
    for c in range(M.shape[1]):
        lo, hi = M.indptr[c], M.indptr[c + 1]
        data[lo:hi], indices[lo:hi] = data[lo:hi][::-1], indices[lo:hi][::-1]
    g["data"], g["indices"], g["indptr"] = data, indices, M.indptr
    g.attrs["encoding-type"] = "csc_matrix"
    g.attrs["encoding-version"] = "0.1.0"
    g.attrs["shape"] = np.array(M.shape)
    f["py/v"] = v
r = subprocess.run([helper, "read", b], check=True, capture_output=True, text=True)
got = json.loads(r.stdout)
check(got["rows"] == 40 and got["cols"] == 25 and got["nnz"] == M.nnz, "shape and nnz read back")
R = sp.csc_matrix((40, 25))
if got["entries"]:
    e = np.array(got["entries"])
    R = sp.csc_matrix((e[:, 2], (e[:, 0].astype(int), e[:, 1].astype(int))), shape=(40, 25))
check(abs(R - M).max() == 0, "entries read back exactly")
check(np.array_equal(np.array(got["v"]), v.astype(np.float64)), "float32 vector read as double exactly")

print("%d passed, %d failed" % (checks - len(failures), len(failures)))
sys.exit(1 if failures else 0)
