#!/usr/bin/python3
"""tec against the peer (the authors' Python pipeline), side by side in one run.

What it measures, per cloud and work item, in alternating runs on the same machine:

  laplacian  the point-cloud Laplacian of the same points with the same K (--k, default 30):
             peer = robust_laplacian.point_cloud_laplacian(X, n_neighbors=K), the call only,
             timed inside its Python process; tec = tec-laplace in its default (corrected)
             mode, timed by its JSON "timings.laplacian_s" (row "laplacian") and by the wall
             time of the whole tec-laplace process, read + write included (row
             "laplacian (tec wall)").
  eigs       the first --eigs (default 200) eigenpairs of one and the same operator: C and M
             come from one untimed tec-laplace run (HDF5 /laplacian/C, /laplacian/M); peer =
             scipy eigsh(C, k, M, sigma=1e-12), the call only, with OMP/OpenBLAS/MKL at one
             thread; tec = tec-eigs, its JSON "timings.eigs_s" (row "eigs") and its process
             wall time (row "eigs (tec wall)").  The "eig rel diff" column is the largest
             |lam_tec - lam_peer| / max(|lam_peer|, 1e-9 max|lam_peer|) over those eigenvalues
             (both tec variants against the peer): a sanity check, expect ~1e-8 or less.
  whole      file in, Laplacian and eigenpairs out, each tool with the authors' settings
             (3 mm voxel filter, 40 neighbours, --eigs eigenpairs); cup and plate only.
             peer = authors_pipeline.py CLOUD STARTS --steps 1, its load_s + laplacian_s +
             eigs_s (row "whole"; no interpreter start-up, no imports) or the wall time of its
             whole process (row "whole (peer wall)"); tec = wall time of
             tec-laplace CLOUD --voxel 0.003 -k 40 --eigs E.  Here the operators differ (tec's
             default corrected operator against the reference one), so the eigenvalue column
             (first 5, marked *) only says they are close, not equal.

Each tec measurement runs twice per repeat: "tec1" with --threads 1, "tecN" without a --threads
flag (tec's own default, see `tec-eigs --help`; it depends on the inherited environment and,
in current builds, on how busy the cores are when tec starts; the counts tec reported are in
the column "tecN threads").  The three variants run in a rotated order per repeat (peer, tec1,
tecN; then tec1, tecN, peer; then tecN, peer, tec1; ...), so slow drift of a shared machine
hits all of them.

How to read the ratios (each computed within one repeat, then median (min-max) over repeats):
  peer/tec1  peer time / tec time with one thread: > 1 means tec is faster, single thread
             against the (single-threaded) peer, the like-for-like comparison;
  peer/tecN  peer time / tec time with the default threads;
  tec1/tecN  tec --threads 1 time / tec default time: >= 1 means the default thread count
             is not slower (it cannot exceed about the thread count).
A ratio whose min-max range straddles 1 is no evidence of a difference.  Absolute times are
medians and only indicative on a shared machine.

--load: quiet (nothing added), hog (one extra busy-loop process on one CPU during the whole
measurement), pair (every tec and peer command runs as two identical processes at once, and
the slower of the two is kept: the tool's speed when the machine is shared with a twin).

Clouds: cup, plate (shared data, 3 mm voxel filter with Open3D, as the peer does; tec gets
exactly those points as an xyz-only PLY), bunny3k (~3,000 points, tec-synth noisy, unevenly
sampled cylinder with a hole, seeded), sphere10k and sphere100k (tec-synth sphere, seeded).
Generated clouds are written without normals so neither side gets a head start.

Needs: /usr/bin/python3 with numpy and h5py for this driver; the peer (--peer, with
robust_laplacian, scipy, and open3d for cup/plate/whole).  Missing peer or data: message, exit 77 (ctest shows it skipped).

Example: bench/side_by_side.py --clouds cup,bunny3k --repeats 5 --json /tmp/sbs.json
"""
import argparse
import datetime
import json
import os
import platform
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time

import clouds

SKIPPED = 77  # ctest's SKIP_RETURN_CODE: a run that cannot compare shows as skipped, not passed

try:
    import h5py
    import numpy as np
except ImportError as exc:  # the driver needs only numpy and h5py
    print(f"side_by_side: skipped: {exc} (run with /usr/bin/python3)", file=sys.stderr)
    sys.exit(SKIPPED)

PEER_PYTHON = "/usr/bin/python3"
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the checkout holding bench/
CLOUDS = ("cup", "plate", "bunny3k", "sphere10k", "sphere100k",
          # held out: never used to choose a threshold (threads, Laplacian size), only to check one
          "saddle15k", "torus25k", "strip40k")
WORKS = ("laplacian", "eigs", "whole")
VARIANTS = ("peer", "tec1", "tecN")
DATA_FILES = {"cup": "cup_X", "plate": "plate_shapes"}
SYNTH = {  # tec-synth arguments of the generated clouds (seeded: the same bytes every run)
    "bunny3k": ["-s", "cylinder", "-n", "3000", "--noise", "0.0004", "--sampling", "uneven",
                "--holes", "1", "--hole-radius", "0.012", "--seed", "11"],
    "sphere10k": ["-s", "sphere", "-n", "10000", "--seed", "1"],
    "sphere100k": ["-s", "sphere", "-n", "100000", "--seed", "1"],
    **clouds.HELD_OUT,
}
VOXEL = 0.003        # the authors' voxel edge (m)
WHOLE_NEIGHBORS = 40  # the authors' n_neighbors, hard-coded in their pipeline
SINGLE_THREAD_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
                     "MKL_NUM_THREADS": "1"}

# The peer-side worker: run under /usr/bin/python3 with PYTHONPATH=<peer>.  It is the only
# place that imports scipy, robust_laplacian and open3d.
PEER_WORKER = r'''
import json, sys, time
mode = sys.argv[1]
if mode == "check":
    out = {}
    import numpy, scipy, h5py, robust_laplacian
    import scipy.sparse.linalg
    from robust_laplacian import point_cloud_laplacian  # the real package, not a stray dir
    out["numpy"] = numpy.__version__
    out["scipy"] = scipy.__version__
    out["robust_laplacian"] = getattr(robust_laplacian, "__file__", "?")
    libs = []
    with open("/proc/self/maps") as maps:
        for line in maps:
            path = line.split()[-1] if len(line.split()) >= 6 else ""
            base = path.rsplit("/", 1)[-1]
            if base.startswith("lib") and any(w in base for w in ("blas", "lapack", "mkl")):
                if path not in libs:
                    libs.append(path)
    out["blas"] = libs
    try:
        import open3d
        out["open3d"] = open3d.__version__
    except Exception as exc:
        out["open3d_error"] = "%s: %s" % (type(exc).__name__, exc)
    print(json.dumps(out))
elif mode == "prep":  # the peer's voxel filter, as in the authors' pipeline
    import numpy as np, open3d as o3d
    cloud, voxel, dest = sys.argv[2], float(sys.argv[3]), sys.argv[4]
    pcd = o3d.io.read_point_cloud(cloud).voxel_down_sample(voxel)
    X = np.ascontiguousarray(np.asarray(pcd.points), dtype=np.float64)
    np.save(dest, X)
    print(json.dumps({"points": int(len(X))}))
elif mode == "laplacian":
    import numpy as np, robust_laplacian
    X = np.ascontiguousarray(np.load(sys.argv[2]), dtype=np.float64)
    k = int(sys.argv[3])
    t0 = time.perf_counter()
    L, M = robust_laplacian.point_cloud_laplacian(X, n_neighbors=k)
    t = time.perf_counter() - t0
    print(json.dumps({"laplacian_s": t, "points": int(L.shape[0]), "nnz_L": int(L.nnz)}))
elif mode == "eigs":
    import numpy as np, h5py, scipy.sparse as sp, scipy.sparse.linalg as sla
    with h5py.File(sys.argv[2], "r") as f:
        g = f["laplacian/C"]
        shape = tuple(int(s) for s in g.attrs["shape"])
        C = sp.csc_matrix((g["data"][...], g["indices"][...], g["indptr"][...]), shape=shape)
        M = sp.diags(f["laplacian/M"][...]).tocsc()
    k = int(sys.argv[3])
    t0 = time.perf_counter()
    lam, Phi = sla.eigsh(C, k, M, sigma=1e-12)
    t = time.perf_counter() - t0
    print(json.dumps({"eigs_s": t, "points": int(shape[0]),
                      "eigenvalues": [float(v) for v in np.sort(lam)]}))
else:
    sys.exit("unknown mode " + mode)
'''

LIVE = set()          # child processes running now (killed on the way out)
LIVE_LOCK = threading.Lock()


def log(msg):
    print(f"[side_by_side] {msg}", file=sys.stderr, flush=True)


class RunError(RuntimeError):
    """A failed command: str() is the short reason, .detail the command and its stderr."""

    def __init__(self, reason, detail=""):
        super().__init__(reason)
        self.detail = detail


# ----------------------------------------------------------------------------- processes

def _spawn(argv, env):
    p = subprocess.Popen(argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    with LIVE_LOCK:
        LIVE.add(p)
    return p


def _finish(p, timeout):
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        raise RunError(f"timed out after {timeout:.0f} s", " ".join(p.args))
    finally:
        with LIVE_LOCK:
            LIVE.discard(p)
    return out, err


def run_once(argv, env, timeout):
    """Run one command; return (stdout, wall seconds)."""
    t0 = time.perf_counter()
    p = _spawn(argv, env)
    out, err = _finish(p, timeout)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        lines = err.strip().splitlines() or ["(no message)"]
        raise RunError(f"{os.path.basename(argv[1] if argv[0] == PEER_PYTHON else argv[0])}"
                       f" exit {p.returncode}: {lines[-1][:160]}",
                       " ".join(argv) + "\n" + err.strip()[-2000:])
    return out, wall


def run_concurrently(specs, timeout):
    """Start every (argv, env) at once; return [(stdout, wall)] in order, each wall its own."""
    results = [None] * len(specs)
    errors = []

    def worker(i, argv, env):
        try:
            results[i] = run_once(argv, env, timeout)
        except Exception as exc:  # reported by the caller
            errors.append(exc)

    threads = [threading.Thread(target=worker, args=(i, a, e), daemon=True)
               for i, (a, e) in enumerate(specs)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]
    return results


def kill_live():
    with LIVE_LOCK:
        procs = list(LIVE)
    for p in procs:
        try:
            p.kill()
            p.wait(timeout=5)
        except Exception:
            pass


def capture(argv, env=None):
    """Small untimed helper command: stdout or '' on failure."""
    try:
        return subprocess.run(argv, env=env, capture_output=True, text=True, timeout=120,
                              check=False).stdout
    except (OSError, subprocess.TimeoutExpired):
        return ""


# ----------------------------------------------------------------------------- PLY

_PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2",
              "int16": "i2", "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4",
              "uint": "u4", "uint32": "u4", "float": "f4", "float32": "f4", "double": "f8",
              "float64": "f8"}


def read_ply_xyz(path):
    """x, y, z of the vertex element of a PLY whose first element is the vertices."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise ValueError(f"{path}: not a PLY file")
    body = data.index(b"\n", end) + 1
    fmt, elements = None, []
    for line in data[:body].decode("ascii", "replace").splitlines():
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "format":
            fmt = parts[1]
        elif parts[0] == "element":
            elements.append((parts[1], int(parts[2]), []))
        elif parts[0] == "property" and elements:
            if parts[1] == "list":
                elements[-1][2].append((parts[-1], None))
            else:
                elements[-1][2].append((parts[2], _PLY_TYPES[parts[1]]))
    if not elements or elements[0][0] != "vertex":
        raise ValueError(f"{path}: the first PLY element is not 'vertex'")
    _, count, props = elements[0]
    if any(t is None for _, t in props):
        raise ValueError(f"{path}: list properties on vertices are not supported")
    names = [n for n, _ in props]
    if fmt == "ascii":
        rows = data[body:].decode("ascii").split("\n")[:count]
        table = np.array([r.split() for r in rows], dtype=np.float64)
        cols = [table[:, names.index(c)] for c in "xyz"]
    else:
        order = "<" if fmt == "binary_little_endian" else ">"
        dtype = np.dtype([(n, order + t) for n, t in props])
        rec = np.frombuffer(data, dtype=dtype, count=count, offset=body)
        cols = [rec[c] for c in "xyz"]
    return np.ascontiguousarray(np.column_stack(cols), dtype=np.float64)


def last_json(out):
    """The JSON object on the last line a worker printed."""
    return json.loads(out.strip().splitlines()[-1])


def write_ply_xyz(path, X):
    header = ("ply\nformat binary_little_endian 1.0\ncomment side_by_side.py: xyz only\n"
              f"element vertex {len(X)}\nproperty double x\nproperty double y\n"
              "property double z\nend_header\n")
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(np.ascontiguousarray(X, dtype="<f8").tobytes())


# ----------------------------------------------------------------------------- helpers

def fmt_time(s):
    if s is None:
        return "–"
    if s < 1e-3:
        return f"{s * 1e6:.0f} µs"
    if s < 1:
        return f"{s * 1e3:.1f} ms"
    return f"{s:.2f} s"


def fmt_ratio(values):
    if not values:
        return "–"
    return f"{statistics.median(values):.2f} ({min(values):.2f}–{max(values):.2f})"


def max_rel_diff(a, b):
    n = min(len(a), len(b))
    if n == 0:
        return None
    a = np.asarray(a[:n], dtype=float)
    b = np.asarray(b[:n], dtype=float)
    floor = 1e-9 * max(float(np.abs(b).max()), 1e-300)
    return float((np.abs(a - b) / np.maximum(np.abs(b), floor)).max())


def rotated(r):
    i = r % len(VARIANTS)
    return list(VARIANTS[i:] + VARIANTS[:i])


# ----------------------------------------------------------------------------- the bench

class Bench:
    def __init__(self, args, tmp, peer_env, tec_env):
        self.a = args
        self.tmp = tmp
        self.peer_env = peer_env
        self.tec_env = tec_env
        self.worker = os.path.join(tmp, "peer_worker.py")
        with open(self.worker, "w") as f:
            f.write(PEER_WORKER)
        self.timeout = None if args.timeout <= 0 else args.timeout
        self.counter = 0

    def tool(self, name):
        return os.path.join(self.a.bin, name)

    def out_path(self, stem):
        self.counter += 1
        return os.path.join(self.tmp, f"{stem}.{self.counter}.h5")

    # --- one measurement of a variant, once or as a concurrent pair -----------------------

    def measure(self, make):
        """make() -> (argv, env, parse(stdout, wall) -> metrics).  Returns the metrics; in
        --load pair, two instances run at once and every numeric metric is the larger."""
        n = 2 if self.a.load == "pair" else 1
        made = [make() for _ in range(n)]
        if n == 1:
            argv, env, parse = made[0]
            return parse(*run_once(argv, env, self.timeout))
        outs = run_concurrently([(m[0], m[1]) for m in made], self.timeout)
        metrics = [m[2](o, w) for m, (o, w) in zip(made, outs)]
        merged = dict(metrics[0])
        for key, val in metrics[0].items():
            if isinstance(val, (int, float)) and not isinstance(val, bool):
                merged[key] = max(m[key] for m in metrics)
        merged["instances"] = metrics
        return merged

    # --- peer-side commands -------------------------------------------------------------

    def peer_argv(self, *rest):
        return [PEER_PYTHON, self.worker, *[str(x) for x in rest]]

    def peer_laplacian(self, cloud):
        def make():
            def parse(out, wall):
                j = last_json(out)
                return {"t": j["laplacian_s"], "wall": wall, "points": j["points"],
                        "nnz_L": j["nnz_L"]}
            return self.peer_argv("laplacian", cloud["npy"], self.a.k), self.peer_env, parse
        return make

    def peer_eigs(self, cloud):
        def make():
            def parse(out, wall):
                j = last_json(out)
                return {"t": j["eigs_s"], "wall": wall, "points": j["points"],
                        "eigenvalues": j["eigenvalues"]}
            return self.peer_argv("eigs", cloud["lap_h5"], self.a.eigs), self.peer_env, parse
        return make

    def peer_whole(self, cloud):
        def make():
            def parse(out, wall):
                j = last_json(out)
                return {"t": j["load_s"] + j["laplacian_s"] + j["eigs_s"], "wall": wall,
                        "load_s": j["load_s"], "laplacian_s": j["laplacian_s"],
                        "eigs_s": j["eigs_s"], "points": j["points"],
                        "eigenvalues": j.get("first_eigs", [])}
            argv = [PEER_PYTHON, os.path.join(self.a.peer, "authors_pipeline.py"),
                    cloud["raw"], cloud["starts"], "--steps", "1", "--eigs", str(self.a.eigs)]
            env = dict(self.tec_env)
            env["PYTHONPATH"] = self.peer_env["PYTHONPATH"]
            return argv, env, parse  # as a user runs it: no thread variables set
        return make

    # --- tec commands ---------------------------------------------------------------------

    def _tec(self, argv_head, threads, stem, parse_json):
        def make():
            out = self.out_path(stem)
            argv = list(argv_head) + ["-o", out, "--json", "-q"]
            if threads is not None:
                argv += ["--threads", str(threads)]

            def parse(stdout, wall):
                try:
                    j = json.loads(stdout)
                    m = parse_json(j, out)
                finally:
                    if os.path.exists(out):
                        os.remove(out)
                m["wall"] = wall
                m["threads"] = j.get("threads")
                m["points"] = j.get("points")
                m["timings"] = j.get("timings", {})
                m["stages_s"] = j.get("stages_s", {})
                return m
            return argv, self.tec_env, parse
        return make

    @staticmethod
    def _eigenvalues(path, count=None):
        with h5py.File(path, "r") as f:
            vals = f["eigs/values"][...]
        return [float(v) for v in (vals if count is None else vals[:count])]

    def tec_laplacian(self, cloud, threads):
        head = [self.tool("tec-laplace"), cloud["ply"], "-k", str(self.a.k)]
        return self._tec(head, threads, "lap", lambda j, out: {"t": j["timings"]["laplacian_s"]})

    def tec_eigs(self, cloud, threads):
        head = [self.tool("tec-eigs"), cloud["lap_h5"], "-k", str(self.a.eigs)]
        return self._tec(head, threads, "eigs", lambda j, out: {
            "t": j["timings"]["eigs_s"], "eigenvalues": self._eigenvalues(out)})

    def tec_whole(self, cloud, threads):
        head = [self.tool("tec-laplace"), cloud["raw"], "--voxel", str(VOXEL),
                "-k", str(WHOLE_NEIGHBORS), "--eigs", str(self.a.eigs)]
        return self._tec(head, threads, "whole", lambda j, out: {
            "t": j["timings"]["total_s"], "eigenvalues": self._eigenvalues(out, 5)})

    # --- clouds ---------------------------------------------------------------------------

    def prepare_cloud(self, name):
        cdir = os.path.join(self.tmp, name)
        os.makedirs(cdir, exist_ok=True)
        cloud = {"name": name, "npy": os.path.join(cdir, "points.npy"),
                 "ply": os.path.join(cdir, "points.ply")}
        if name in DATA_FILES:
            raw = os.path.join(self.a.data, DATA_FILES[name] + ".ply")
            cloud["raw"] = raw
            cloud["starts"] = os.path.join(self.a.data, DATA_FILES[name] + ".starts.csv")
            run_once(self.peer_argv("prep", raw, VOXEL, cloud["npy"]), self.peer_env,
                     self.timeout)
            X = np.load(cloud["npy"])
            cloud["source"] = f"{raw}, Open3D voxel {VOXEL * 1e3:g} mm"
        else:
            synth = os.path.join(cdir, "synth.ply")
            argv = [self.tool("tec-synth"), *SYNTH[name], "-o", synth, "-q"]
            run_once(argv, self.tec_env, self.timeout)
            X = read_ply_xyz(synth)
            np.save(cloud["npy"], X)
            cloud["source"] = "tec-synth " + " ".join(SYNTH[name])
        write_ply_xyz(cloud["ply"], X)
        cloud["points"] = int(len(X))
        return cloud

    def ensure_lap_h5(self, cloud):
        """C, M of the points with K neighbours, tec's default mode: the eigs operator."""
        if "lap_h5" in cloud:
            return
        path = os.path.join(self.tmp, cloud["name"], "laplacian.h5")
        out, _ = run_once([self.tool("tec-laplace"), cloud["ply"], "-k", str(self.a.k),
                           "-o", path, "--json", "-q"], self.tec_env, self.timeout)
        cloud["lap_h5"] = path
        cloud["lap_points"] = json.loads(out).get("points")

    # --- one (cloud, work) pair -------------------------------------------------------------

    def variants(self, cloud, work):
        if work == "laplacian":
            return {"peer": self.peer_laplacian(cloud), "tec1": self.tec_laplacian(cloud, 1),
                    "tecN": self.tec_laplacian(cloud, None)}
        if work == "eigs":
            self.ensure_lap_h5(cloud)
            return {"peer": self.peer_eigs(cloud), "tec1": self.tec_eigs(cloud, 1),
                    "tecN": self.tec_eigs(cloud, None)}
        return {"peer": self.peer_whole(cloud), "tec1": self.tec_whole(cloud, 1),
                "tecN": self.tec_whole(cloud, None)}

    def run_pair(self, cloud, work):
        tag = f"{cloud['name']}/{work}"
        makers = self.variants(cloud, work)
        result = {"cloud": cloud["name"], "work": work, "points": cloud["points"],
                  "source": cloud["source"], "runs": [], "note": ""}
        for r in range(self.a.repeats):
            order = rotated(r)
            rep = {"repeat": r, "order": order}
            for v in order:
                m = self.measure(makers[v])
                rep[v] = m
                log(f"{tag} repeat {r + 1}/{self.a.repeats} {v}: {fmt_time(m['t'])}"
                    f" (wall {fmt_time(m['wall'])})")
            result["runs"].append(rep)
            slowest = max(rep[v]["wall"] for v in VARIANTS)
            if self.a.max_seconds > 0 and slowest > self.a.max_seconds \
                    and r + 1 < self.a.repeats:
                result["note"] = (f"stopped after {r + 1} repeat(s): a run took "
                                  f"{slowest:.0f} s > --max-seconds {self.a.max_seconds:g}")
                log(f"{tag}: {result['note']}")
                break
        first = result["runs"][0]
        result["points"] = first["tec1"].get("points") or cloud["points"]
        peer_points = first["peer"].get("points")
        if peer_points is not None and peer_points != result["points"]:
            mismatch = f"points differ: peer {peer_points}, tec {result['points']}"
            result["note"] = "; ".join(x for x in (result["note"], mismatch) if x)
            log(f"{tag}: {mismatch}")
        result["tec_threads"] = first["tecN"].get("threads")
        if work in ("eigs", "whole"):
            peer_vals = first["peer"]["eigenvalues"]
            diffs = [max_rel_diff(first[v]["eigenvalues"], peer_vals) for v in ("tec1", "tecN")]
            result["eig_rel_diff"] = max(d for d in diffs if d is not None) if any(
                d is not None for d in diffs) else None
            result["eig_compared"] = min(len(peer_vals), len(first["tec1"]["eigenvalues"]))
            result["first_eigenvalues"] = {v: first[v]["eigenvalues"][:5] for v in VARIANTS}
            # keep the raw JSON lean: full eigenvalue lists only from the first repeat
            for rep in result["runs"][1:]:
                for v in VARIANTS:
                    rep[v].pop("eigenvalues", None)
                    for inst in rep[v].get("instances", []):
                        inst.pop("eigenvalues", None)
        return result


# ----------------------------------------------------------------------------- report

ROWS = {  # work -> [(row label, peer metric, tec metric)]
    "laplacian": [("laplacian", "t", "t"), ("laplacian (tec wall)", "t", "wall")],
    "eigs": [("eigs", "t", "t"), ("eigs (tec wall)", "t", "wall")],
    "whole": [("whole", "t", "wall"), ("whole (peer wall)", "wall", "wall")],
}


def summarize(result):
    rows = []
    runs = result["runs"]
    for i, (label, pk, tk) in enumerate(ROWS[result["work"]]):
        peer = [rep["peer"][pk] for rep in runs]
        tec1 = [rep["tec1"][tk] for rep in runs]
        tecn = [rep["tecN"][tk] for rep in runs]
        row = {"cloud": result["cloud"], "work": label, "points": result["points"],
               "repeats": len(runs),
               "peer_median_s": statistics.median(peer),
               "tec1_median_s": statistics.median(tec1),
               "tecN_median_s": statistics.median(tecn),
               "peer_over_tec1": [p / t for p, t in zip(peer, tec1)],
               "peer_over_tecN": [p / t for p, t in zip(peer, tecn)],
               "tec1_over_tecN": [a / b for a, b in zip(tec1, tecn)],
               "tecN_threads": sorted({rep["tecN"].get("threads") for rep in runs
                                       if rep["tecN"].get("threads") is not None}),
               "eig_rel_diff": result.get("eig_rel_diff") if i == 0 else None,
               "note": result.get("note", "") if i == 0 else ""}
        rows.append(row)
    return rows


def markdown_table(rows, whole_marker):
    head = ["cloud", "work", "points", "peer median", "tec 1-thread median",
            "tec default median", "peer/tec1 median (min–max)", "peer/tecN median (min–max)",
            "tec1/tecN median (min–max)", "tecN threads", "eig rel diff", "n"]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for r in rows:
        if r.get("error"):
            pts = r.get("points")
            msg = r["error"].replace("|", "/")
            lines.append(f"| {r['cloud']} | {r['work']} | "
                         f"{'–' if pts is None else format(pts, ',')} | failed: {msg} |"
                         + " |" * (len(head) - 4))
            continue
        diff = r["eig_rel_diff"]
        if diff is None:
            diff_s = "–"
        else:
            diff_s = f"{diff:.1e}" + ("*" if r["work"].startswith("whole") and whole_marker
                                      else "")
        n = str(r["repeats"]) + (" †" if r["note"] else "")
        lines.append("| " + " | ".join([
            r["cloud"], r["work"], f"{r['points']:,}", fmt_time(r["peer_median_s"]),
            fmt_time(r["tec1_median_s"]), fmt_time(r["tecN_median_s"]),
            fmt_ratio(r["peer_over_tec1"]), fmt_ratio(r["peer_over_tecN"]),
            fmt_ratio(r["tec1_over_tecN"]),
            "/".join(map(str, r["tecN_threads"])) or "?", diff_s, n]) + " |")
    return "\n".join(lines)


def machine_info(args, peer_info, loadavg_start, loadavg_end, started):
    model = "?"
    for line in capture(["lscpu"]).splitlines():
        if line.startswith("Model name"):
            model = line.split(":", 1)[1].strip()
            break
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = os.cpu_count()
    tec_version = capture([os.path.join(args.bin, "tec-eigs"), "--version"]).strip() or "?"
    tec_blas = []
    for line in capture(["ldd", os.path.join(args.bin, "tec-eigs")]).splitlines():
        parts = line.split()
        if len(parts) >= 3 and any(w in parts[0] for w in ("blas", "lapack", "mkl")):
            real = os.path.realpath(parts[2]) if parts[2].startswith("/") else parts[2]
            tec_blas.append(f"{parts[0]} → {real}")
    return {
        "date": started,
        "host": platform.node(),
        "cpu_model": model,
        "nproc": usable,
        "cpu_count": os.cpu_count(),
        "load": args.load,
        "loadavg_start": loadavg_start,
        "loadavg_end": loadavg_end,
        "tec_version": tec_version,
        "tec_blas": tec_blas,
        "peer_blas": peer_info.get("blas", []),
        "numpy_driver": np.__version__,
        "numpy_peer": peer_info.get("numpy"),
        "scipy_peer": peer_info.get("scipy"),
        "open3d_peer": peer_info.get("open3d"),
        "h5py_driver": h5py.__version__,
        "tec_env_threads": {k: os.environ[k] for k in ("OMP_NUM_THREADS",
                                                       "SLURM_CPUS_PER_TASK")
                            if k in os.environ},
    }


def binaries_stamp(bindir):
    """Size and mtime of the tec binaries used: a rebuild during the run shows up."""
    stamp = {}
    for tool in ("tec-laplace", "tec-eigs", "tec-synth"):
        try:
            st = os.stat(os.path.join(bindir, tool))
            stamp[tool] = [st.st_size, st.st_mtime_ns]
        except OSError:
            stamp[tool] = None
    return stamp


def read_loadavg():
    try:
        with open("/proc/loadavg") as f:
            return f.read().strip()
    except OSError:
        return "?"


# ----------------------------------------------------------------------------- main

def parse_args(argv):
    ap = argparse.ArgumentParser(
        description="Benchmark tec against the peer (the authors' Python pipeline) side by "
                    "side: alternating runs, ratios peer/tec with their spread. Markdown "
                    "table on stdout, progress on stderr. See the top of this file for what "
                    "each row measures.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "tools"),
                    help="directory with tec-laplace, tec-eigs, tec-synth")
    ap.add_argument("--peer", default=os.path.join(REPO, "..", "shared", "peer"),
                    help="peer directory (robust_laplacian, authors_pipeline.py), put on "
                         "PYTHONPATH of /usr/bin/python3")
    ap.add_argument("--data", default=os.path.join(REPO, "..", "shared", "data"),
                    help="shared data with cup_X.ply, plate_shapes.ply and their .starts.csv")
    ap.add_argument("--clouds", default="cup,plate,bunny3k,sphere10k,sphere100k",
                    help="comma-separated subset of: " + ", ".join(CLOUDS))
    ap.add_argument("--work", default="all",
                    help="comma-separated subset of: laplacian, eigs, whole (or 'all')")
    ap.add_argument("--repeats", type=int, default=5,
                    help="alternating repeats per cloud and work item")
    ap.add_argument("--k", type=int, default=30,
                    help="neighbours for 'laplacian' and for the 'eigs' operator, both sides "
                         "('whole' always uses the authors' 40)")
    ap.add_argument("--eigs", type=int, default=200, help="number of eigenpairs")
    ap.add_argument("--load", choices=("quiet", "hog", "pair"), default="quiet",
                    help="quiet: nothing added; hog: one busy-loop process during the whole "
                         "measurement; pair: each command runs as two identical processes at "
                         "once, the slower counts")
    ap.add_argument("--max-seconds", type=float, default=120,
                    help="after a repeat in which one run took longer than this, stop "
                         "repeating that cloud/work pair (0: never)")
    ap.add_argument("--timeout", type=float, default=1800,
                    help="kill a single command after this many seconds (0: never)")
    ap.add_argument("--json", metavar="FILE", help="write every raw timing to FILE")
    ap.add_argument("--max-eig-diff", type=float, metavar="REL",
                    help="exit 1 when tec's and the peer's eigenvalues of the same operator "
                         "differ by more than REL (relative; the 'eigs' rows): a smoke test")
    a = ap.parse_args(argv)
    a.clouds = [c.strip() for c in a.clouds.split(",") if c.strip()]
    bad = [c for c in a.clouds if c not in CLOUDS]
    if bad:
        ap.error(f"unknown cloud(s) {', '.join(bad)}; choose from {', '.join(CLOUDS)}")
    a.work = list(WORKS) if a.work.strip() == "all" else \
        [w.strip() for w in a.work.split(",") if w.strip()]
    bad = [w for w in a.work if w not in WORKS]
    if bad:
        ap.error(f"unknown work item(s) {', '.join(bad)}; choose from {', '.join(WORKS)}")
    if a.repeats < 1:
        ap.error("--repeats must be at least 1")
    if a.k < 3 or a.eigs < 1:
        ap.error("--k must be at least 3 and --eigs at least 1")
    return a


def check_peer(args, peer_env, worker_path):
    """The peer's imports, versions and BLAS, or None with the reason."""
    if not os.path.isfile(PEER_PYTHON):
        return None, f"{PEER_PYTHON} not found"
    if not os.path.isdir(os.path.join(args.peer, "robust_laplacian")):
        return None, f"no peer at {args.peer}"
    try:
        out, _ = run_once([PEER_PYTHON, worker_path, "check"], peer_env, 300)
        return last_json(out), None
    except (RunError, ValueError, IndexError) as exc:
        return None, f"peer not importable ({exc})"


def _on_sigterm(signum, frame):
    raise SystemExit(128 + signum)


def main(argv=None):
    args = parse_args(argv)
    started = datetime.datetime.now().astimezone().isoformat(timespec="seconds")
    for tool in ("tec-laplace", "tec-eigs", "tec-synth"):
        if not os.access(os.path.join(args.bin, tool), os.X_OK):
            print(f"side_by_side: {tool} not found in {args.bin} (build tec or pass --bin)",
                  file=sys.stderr)
            return 1

    base_env = dict(os.environ)
    base_env.pop("PYTHONPATH", None)
    tec_env = dict(base_env)
    peer_env = dict(base_env, PYTHONPATH=args.peer, **SINGLE_THREAD_ENV)

    # SIGTERM as an exception, so the finally below kills the hog and the children
    signal.signal(signal.SIGTERM, _on_sigterm)

    with tempfile.TemporaryDirectory(prefix="tec-side-by-side-") as tmp:
        bench = Bench(args, tmp, peer_env, tec_env)
        peer_info, why = check_peer(args, peer_env, bench.worker)
        if peer_info is None:
            print(f"side_by_side: skipped: {why}", file=sys.stderr)
            return SKIPPED
        skipped = []
        clouds = []
        for name in args.clouds:
            if name in DATA_FILES:
                if "open3d" not in peer_info:
                    skipped.append(f"{name}: open3d not importable by the peer "
                                   f"({peer_info.get('open3d_error', '?')})")
                    continue
                stem = os.path.join(args.data, DATA_FILES[name])
                missing = [p for p in (stem + ".ply", stem + ".starts.csv")
                           if not os.path.isfile(p)]
                if missing:
                    skipped.append(f"{name}: shared data absent ({', '.join(missing)})")
                    continue
            clouds.append(name)
        for s in skipped:
            log(f"skipped {s}")
        if not clouds:
            print("side_by_side: skipped: none of the requested clouds is available",
                  file=sys.stderr)
            return SKIPPED
        if "whole" in args.work and not os.path.isfile(
                os.path.join(args.peer, "authors_pipeline.py")):
            log("no authors_pipeline.py in the peer: 'whole' skipped")
            args.work = [w for w in args.work if w != "whole"]

        loadavg_start = read_loadavg()
        stamp_start = binaries_stamp(args.bin)
        hog = None
        results, rows = [], []
        try:
            if args.load == "hog":
                hog = subprocess.Popen([PEER_PYTHON, "-c", "while True: pass"],
                                       stdin=subprocess.DEVNULL)
                log(f"CPU hog started (pid {hog.pid})")
            for name in clouds:
                log(f"preparing {name}")
                try:
                    cloud = bench.prepare_cloud(name)
                except RunError as exc:
                    log(f"{name}: preparation failed: {exc}\n{exc.detail}")
                    rows.append({"cloud": name, "work": "prepare", "error": str(exc)[:200]})
                    continue
                log(f"{name}: {cloud['points']:,} points ({cloud['source']})")
                for work in args.work:
                    if work == "whole" and name not in DATA_FILES:
                        log(f"{name}/whole: skipped (no capture file or start positions)")
                        continue
                    try:
                        res = bench.run_pair(cloud, work)
                    except (RunError, KeyError, ValueError, OSError) as exc:
                        msg = str(exc).strip().splitlines()[0][:200]
                        log(f"{name}/{work}: failed: {exc}\n{getattr(exc, 'detail', '')}")
                        rows.append({"cloud": name, "work": work, "points": cloud["points"],
                                     "error": msg})
                        results.append({"cloud": name, "work": work, "error": str(exc)})
                        continue
                    results.append(res)
                    rows.extend(summarize(res))
        finally:
            if hog is not None:
                hog.kill()
                hog.wait()
                log("CPU hog stopped")
            kill_live()
        loadavg_end = read_loadavg()
        stamp_end = binaries_stamp(args.bin)

    info = machine_info(args, peer_info, loadavg_start, loadavg_end, started)
    info["binaries_start"], info["binaries_end"] = stamp_start, stamp_end
    rebuilt = [t for t in stamp_start if stamp_start[t] != stamp_end[t]]
    threads = sorted({r.get("tec_threads") for r in results if r.get("tec_threads")})
    print("## tec vs peer, side by side\n")
    print(f"- date: {info['date']}; host: {info['host']}")
    print(f"- CPU: {info['cpu_model']}; nproc: {info['nproc']}")
    print(f"- load: {info['load']}; /proc/loadavg start: {info['loadavg_start']}; "
          f"end: {info['loadavg_end']}")
    print(f"- tec: {info['tec_version']}; default threads reported: "
          f"{', '.join(map(str, threads)) or '?'}"
          + (f" (environment: {info['tec_env_threads']})" if info["tec_env_threads"] else ""))
    print(f"- tec-eigs BLAS/LAPACK: {'; '.join(info['tec_blas']) or '?'}")
    print(f"- peer: numpy {info['numpy_peer']}, scipy {info['scipy_peer']}, open3d "
          f"{info['open3d_peer'] or 'absent'}; BLAS: {'; '.join(info['peer_blas']) or '?'}")
    print(f"- driver: numpy {info['numpy_driver']}, h5py {info['h5py_driver']}")
    print(f"- repeats: {args.repeats}; K: {args.k} (whole: {WHOLE_NEIGHBORS}); eigenpairs: "
          f"{args.eigs}")
    if skipped:
        print(f"- skipped: {'; '.join(skipped)}")
    if rebuilt:
        print(f"- WARNING: {', '.join(rebuilt)} changed on disk during the run (rebuilt?): "
              "the repeats may mix two builds")
    print()
    print(markdown_table(rows, whole_marker=True))
    print()
    print("Ratios > 1: tec faster (peer/tec) or default threads faster than one (tec1/tecN). "
          "Rows '(tec wall)' compare the peer's timed call with tec's whole process; "
          "'whole' is file in, eigenpairs out.")
    if any(r.get("work", "").startswith("whole") and r.get("eig_rel_diff") is not None
           for r in rows):
        print("* whole: tec's default operator against the reference one, first 5 "
              "eigenvalues: close, not equal by design.")
    notes = [f"{r['cloud']}/{r['work']}: {r['note']}" for r in rows if r.get("note")]
    for n in notes:
        print(f"† {n}")

    if args.json:
        payload = {"meta": info, "config": {k: v for k, v in vars(args).items()},
                   "skipped": skipped, "results": results,
                   "rows": [{k: v for k, v in r.items()} for r in rows]}
        with open(args.json, "w") as f:
            json.dump(payload, f, indent=1)
        log(f"raw timings written to {args.json}")
    if args.max_eig_diff is not None:
        worst = [r["eig_rel_diff"] for r in rows
                 if r.get("work") == "eigs" and r.get("eig_rel_diff") is not None]
        if any(not (d <= args.max_eig_diff) for d in worst):
            print(f"side_by_side: eigenvalues differ from the peer's by {max(worst):.3g} "
                  f"(> {args.max_eig_diff:g})", file=sys.stderr)
            return 1
        if not worst and not skipped:
            print("side_by_side: --max-eig-diff given but no eigenvalues were compared",
                  file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        kill_live()
        print("side_by_side: interrupted", file=sys.stderr)
        sys.exit(130)
