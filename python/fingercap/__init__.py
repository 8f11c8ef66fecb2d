"""fingercap: the tendon model of the index finger from Python.

A thin layer over libfingercap (the shared library; its C interface is fingercap.h) through
ctypes: every call is the library's, the numbers are the command line's, and results come back as
numpy arrays.

    import fingercap
    m = fingercap.Model.builtin("human")
    s = m.solve(FDP="weight:10", start="flexed")       # the free finger
    s.angles_deg, s.tensions, s.slack_mm, s.moment_arms_mm
    w = m.solve(FDP="weight:20", start="flexed", contact="pin")
    w.tip_force_N                                       # tared, base frame
    f = m.forces("flexed", contact="pin")
    f.compliant.vertices_N, f.compliant.volume_N3      # the compliant zonotope (tangent)
    f.exact.max_strict_N["palmar"]                      # the static set exact over the slack patterns
    f.torque_map.vertices_N                             # the static set's torque-map tangent
    p = m.forces("flexed", without="LUM,DI,PI")         # the intrinsics paralysed
    r = m.reach(samples=1000)                           # the reachable (PIP, DIP) region
    c = m.coupling(fingers=20)                          # PIP:DIP slopes and envelope

Errors of the library (a bad argument, a solve that does not converge) are raised as
fingercap.Error with the library's message. The library is found from $FINGERCAP_LIB, beside this
package in a source tree (build/src/libfingercap.so), in the source tree `pip install ./python` was
run from, or where the system keeps libraries (make install; a prefix outside the linker's path needs
FINGERCAP_LIB=PREFIX/lib/libfingercap.so). ctypes drops
the GIL for the duration of every library call, so long calls (force sets, reachable regions) run
in parallel from several Python threads.
"""
import ctypes
import ctypes.util
import csv
import json
import os
import tempfile
import threading

import numpy as np

__all__ = ["Error", "NotConverged", "Model", "Table", "design", "fit", "population", "version"]

JOINTS = ("ab", "mcp", "pip", "dip")


class Error(Exception):
    """A call the library refused, with its message."""


class NotConverged(Error):
    """A computation that did not converge (no result is reported)."""


def _find_library():
    env = os.environ.get("FINGERCAP_LIB")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    for p in (os.path.join(here, "..", "..", "build", "src", "libfingercap.so"), os.path.join(here, "..", "..", "src", "libfingercap.so"),
              os.path.join(here, "libfingercap.so")):
        if os.path.exists(p):
            return p
    try:  # installed with pip from a source tree: that tree's library
        from . import _where
        if _where.TREE_LIB and os.path.exists(_where.TREE_LIB):
            return _where.TREE_LIB
    except ImportError:
        pass
    found = ctypes.util.find_library("fingercap")
    if not found:
        raise ImportError("libfingercap not found: set FINGERCAP_LIB, build it (make) or install it (make install)")
    return found


_lib = ctypes.CDLL(_find_library())
_lib.fingercap_version.restype = ctypes.c_char_p
_lib.fingercap_strerror.restype = ctypes.c_char_p
_lib.fingercap_strerror.argtypes = [ctypes.c_int]
_lib.fingercap_open.restype = ctypes.c_void_p
_lib.fingercap_open.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_ulong]
_lib.fingercap_close.argtypes = [ctypes.c_void_p]
_lib.fingercap_free.argtypes = [ctypes.c_void_p]
_lib.fingercap_solve_many.restype = ctypes.c_int
_lib.fingercap_solve_many.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_int,
                                      ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p,
                                      ctypes.c_char_p, ctypes.c_ulong]
_lib.fingercap_call.restype = ctypes.c_int
_lib.fingercap_call.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.POINTER(ctypes.c_char_p),
                                ctypes.POINTER(ctypes.c_char_p), ctypes.POINTER(ctypes.c_void_p)]


def version():
    """The library's version, "0.1.0"."""
    return _lib.fingercap_version().decode()


class _Context:
    """One library context for the whole process (the library is thread-safe)."""
    _ctx = None
    _lock = threading.Lock()

    @classmethod
    def get(cls):
        with cls._lock:
            if cls._ctx is None:
                err = ctypes.create_string_buffer(1024)
                c = _lib.fingercap_open(b"human", None, err, len(err))
                if not c:
                    raise Error(err.value.decode())
                cls._ctx = c
            return cls._ctx


def _call(call, **args):
    for k, v in args.items():  # a NUL would end the C string early: the library would see less than given
        if "\0" in k or "\0" in str(v):
            raise ValueError("%s: a NUL character in %r" % (call, k if "\0" in k else v))
    keys = [k.encode() for k in args]
    vals = [str(v).encode() for v in args.values()]
    K = (ctypes.c_char_p * max(1, len(keys)))(*keys)
    V = (ctypes.c_char_p * max(1, len(vals)))(*vals)
    out = ctypes.c_void_p()
    rc = _lib.fingercap_call(_Context.get(), call.encode(), len(keys), K, V, ctypes.byref(out))
    text = ctypes.string_at(out.value).decode() if out.value else "{}"
    _lib.fingercap_free(out)
    doc = json.loads(text)
    if rc == 3:
        raise NotConverged(doc.get("error") or "{} did not converge: {}".format(call, doc.get("status", "")))
    if rc != 0:
        raise Error(doc.get("error") or _lib.fingercap_strerror(rc).decode())
    return doc


def _posture(p):
    """a posture name, or four angles in degrees"""
    if isinstance(p, str):
        return p
    a = np.asarray(p, dtype=float).ravel()
    if a.size != 4:
        raise ValueError("a posture is a name or four angles ab, mcp, pip, dip in degrees")
    return ",".join("%.10g" % x for x in a)


class State:
    """A steady state: what `fingercap solve --json` prints, as arrays.

    angles_deg (4: ab, mcp, pip, dip), elements (names), tensions (N), slack_mm, moment_arms_mm
    (elements x 4, 0 where an element does not cross a joint), excursions_mm (per tendon),
    tip_mm, tip_force_N (tared, base frame; None without contact), reactions_Nmm, and raw (the
    whole JSON document)."""

    def __init__(self, doc):
        self.raw = doc
        self.angles_deg = np.array([doc["q_deg"][j] for j in JOINTS])
        self.elements = list(doc["tension_N"].keys())
        self.tensions = np.array([doc["tension_N"][e] for e in self.elements])
        self.slack_mm = np.array([doc["slack_mm"][e] for e in self.elements])
        self.moment_arms_mm = np.array([[doc["moment_arm_mm"][e].get(j, 0.0) for j in JOINTS] for e in self.elements])
        self.tendons = list(doc["excursion_mm"].keys())
        self.excursions_mm = np.array([doc["excursion_mm"][t] for t in self.tendons])
        self.tip_mm = np.array(doc["tip_mm"])
        tf = doc.get("tip_force_N")
        self.tip_force_N = np.array(tf["base"]) if tf else None
        self.tip_force_distal_N = np.array(tf["distal"]) if tf else None
        self.reactions_Nmm = np.array([doc["reaction_Nmm"][j] for j in JOINTS])
        self.proximal_slip_N = doc["proximal_slip_N"]
        self.terminal_slip_N = doc["terminal_slip_N"]
        self.iterations = doc["iterations"]
        self.command = doc["command"]

    def tension(self, element):
        return float(self.tensions[self.elements.index(element)])


class ForceSet:
    """One feasible fingertip force set: vertices_N (n x 3, base frame), volume_N3, max_strict_N
    (the largest force strictly along each distal direction, None where there is none) and
    support_N (along the base axes)."""

    def __init__(self, doc):
        self.raw = doc
        self.vertices_N = np.array(doc["vertices_N"], dtype=float).reshape(-1, 3)
        self.volume_N3 = doc["volume_N3"]
        self.max_strict_N = {k: (v["force"] if v else None) for k, v in doc["max_strict_N"].items()}
        self.support_N = dict(doc["support_N"])


class ExactSet:
    """The static set exact over the extensor network's slack patterns (the figures `fingercap
    forces` reports as the static set's): max_strict_N (direction -> N, None where there is none),
    slack (direction -> the slack elements at the optimum), tensions_N (direction -> tendon -> N),
    patterns (how many slack patterns the tension box reaches), why_none (direction -> why there is
    no maximum). Here (a tangent answer, the same as the explorer's) only the maxima are computed:
    polytope is False and the whole set is `fingercap forces`'."""

    def __init__(self, doc):
        self.raw = doc
        self.patterns = doc.get("patterns")
        self.polytope = doc.get("polytope", False)
        self.why_none = dict(doc.get("why_none", {}))
        self.vertices_N = np.array(doc["vertices_N"], dtype=float).reshape(-1, 3) if "vertices_N" in doc else None
        m = doc["max_strict_N"]
        self.max_strict_N = {k: (v["force"] if v else None) for k, v in m.items()}
        self.slack = {k: (v["slack"] if v else None) for k, v in m.items()}
        self.tensions_N = {k: (dict(v["tensions_N"]) if v else None) for k, v in m.items()}


class Forces:
    """The force sets at a posture, named as `fingercap forces --json` and the explorer name them:
    compliant (the zonotope of the tangent map, ForceSet), exact (the static set exact over the
    slack patterns, ExactSet; None where the static set does not exist: a straight finger) and
    torque_map (the static set's tangent, the torque map of uniform 10 N: one slack pattern's linear
    map, ForceSet; None where there is no static set). The torque map's maxima can miss the exact
    ones by up to a newton: exact.max_strict_N is the static maximum a report names."""

    def __init__(self, doc):
        self.raw = doc
        self.posture_deg = np.array([doc["posture_deg"][j] for j in JOINTS])
        self.compliant = ForceSet(doc["compliant"]) if doc.get("compliant") else None
        self.exact = ExactSet(doc["exact"]) if doc.get("exact") else None
        self.torque_map = ForceSet(doc["torque_map"]) if doc.get("torque_map") else None
        self.command = doc["command"]


class Reach:
    """The reachable (PIP, DIP) region of the free finger: points_deg (n x 2), hull_deg, area_deg2."""

    def __init__(self, doc):
        self.raw = doc
        self.points_deg = np.array(doc["pip_dip_deg"], dtype=float).reshape(-1, 2)
        self.hull_deg = np.array(doc["hull_deg"], dtype=float).reshape(-1, 2)
        self.area_deg2 = doc["area_deg2"]
        self.samples = doc["samples"]


class Coupling:
    """The PIP:DIP coupling of a population of perturbed fingers under the coupling protocol (FDP
    pulled to flex, then released while the extensor pulls): the DIP:PIP slopes (nominal finger,
    5th, 50th and 95th percentiles) and the flexion branch's envelope (envelope: rows of PIP,
    count, DIP min, p5, median, p95, max, in degrees). arm_sign_turned: how many perturbed fingers
    had a moment arm turned over by the draw (the element turning its joint the other way);
    stiffness_floored: how many had a joint stiffness drawn below 1 N mm/rad and held there."""

    def __init__(self, doc):
        self.raw = doc
        self.slope_nominal = doc["slope_nominal"]
        self.slope_p5, self.slope_median, self.slope_p95 = doc["slope_p5"], doc["slope_median"], doc["slope_p95"]
        self.envelope = np.array(doc["envelope_flexion"], dtype=float).reshape(-1, 7)
        self.fingers, self.converged = doc["fingers"], doc["converged"]
        self.arm_sign_turned = doc["fingers_arm_sign_turned"]
        self.stiffness_floored = doc["fingers_stiffness_floored"]
        self.command = doc["command"]


class Table:
    """A table the command line writes (CSV), as numpy arrays by column: table["palmar_N"] is a float
    array (NaN where the field is empty), a column of words an array of str. columns lists them in the
    file's order, path is the file, comments its header lines (the provenance: version, checksum,
    command line, seed). to_pandas() gives a DataFrame where pandas is installed."""

    def __init__(self, path):
        self.path = path
        self.comments = []
        with open(path, newline="") as f:
            lines = []
            for line in f:
                if line.startswith("#"):
                    self.comments.append(line.rstrip("\n"))
                else:
                    lines.append(line)
        rows = list(csv.reader(lines))
        self.columns = rows[0] if rows else []
        body = rows[1:]
        self._cols = {}
        for i, name in enumerate(self.columns):
            vals = [r[i] if i < len(r) else "" for r in body]
            try:
                self._cols[name] = np.array([float(v) if v != "" else np.nan for v in vals])
            except ValueError:
                self._cols[name] = np.array(vals, dtype=str)

    def __getitem__(self, name):
        return self._cols[name]

    def __len__(self):
        return len(next(iter(self._cols.values()))) if self._cols else 0

    def to_pandas(self):
        import pandas as pd  # only where installed
        return pd.DataFrame({c: self._cols[c] for c in self.columns})


class Folder:
    """What a call wrote: out (the folder), files (their names), said (what it printed: the headline,
    the report's path), and its tables: tables["design.csv"] is a Table, report the report's text."""

    def __init__(self, doc):
        self.raw = doc
        self.out = doc["out"]
        self.files = list(doc["files"])
        self.said = doc.get("said", "")
        self.tables = {f: Table(os.path.join(self.out, f)) for f in self.files if f.endswith(".csv")}
        rp = os.path.join(self.out, "report.md")
        self.report = open(rp).read() if os.path.exists(rp) else None


def _out(out, call):
    """the output folder: the one given, or a new temporary one (kept: the results are there)"""
    if out is None:
        return os.path.join(tempfile.mkdtemp(prefix="fingercap_%s_" % call), call)
    return os.fspath(out)


class MapResult(Folder):
    """A force map (`fingercap map`): mcp_deg and pip_deg (the grid's axes), and per quantity a 2-D
    array (MCP x PIP, NaN where infeasible): palmar_N, distal_N, dorsal_N, volume_N3, and dip_deg
    (the DIP angle at each posture); grid is the whole grid.csv Table."""

    def __init__(self, doc):
        super().__init__(doc)
        g = self.grid = self.tables["grid.csv"]
        self.mcp_deg = np.unique(g["mcp_deg"])
        self.pip_deg = np.unique(g["pip_deg"])
        shape = (len(self.mcp_deg), len(self.pip_deg))
        for q in ("palmar_N", "distal_N", "dorsal_N", "volume_N3", "dip_deg"):
            setattr(self, q, g[q].reshape(shape))


class DesignResult(Folder):
    """An exoskeleton design (`fingercap design`): design (the design.csv Table: per posture and
    required force, whether the finger makes it alone, its capacity and margin, the assist torques
    and tensions), uncertainty (the same on every parameter set, uncertainty.csv), report."""

    def __init__(self, doc):
        super().__init__(doc)
        self.design = self.tables.get("design.csv")
        self.uncertainty = self.tables.get("uncertainty.csv")


class FitResult(Folder):
    """A fit (`fingercap fit`): model (the fitted set, a Model), params (its parameter file),
    parameters (parameters.csv: each free parameter's prior, fitted value and standard error),
    residuals (residuals.csv: every measured value, predicted by the base, the fit and the
    cross-validation), report."""

    def __init__(self, doc):
        super().__init__(doc)
        self.params = os.path.join(self.out, "params.ini")
        self.model = Model.load(self.params)
        self.parameters = self.tables.get("parameters.csv")
        self.residuals = self.tables.get("residuals.csv")


class PopulationResult(Folder):
    """A population (`fingercap population`): percentiles (percentiles.csv: per output its
    percentiles with their confidence bounds and the share meeting a requirement), fingers
    (fingers.csv: every finger's parameters and outputs), sobol and morris where the file asks."""

    def __init__(self, doc):
        super().__init__(doc)
        self.percentiles = self.tables.get("percentiles.csv")
        self.fingers = self.tables.get("fingers.csv")
        self.sobol = self.tables.get("sobol.csv")
        self.morris = self.tables.get("morris.csv")


def design(file, out=None, model=None, compare=None, posterior=None, force=False):
    """run a design file (`fingercap design FILE`): on its model (or model), and on the other
    parameter sets (compare "human,human-fit" by default, "none": the model alone) and a fit's
    posterior draws (posterior: a fit's folder), into out (default: a new temporary folder)"""
    args = {"file": os.fspath(file), "out": _out(out, "design"), "force": int(bool(force))}
    for k, v in (("model", model), ("compare", compare), ("posterior", posterior)):
        if v is not None:
            args[k] = v.path if isinstance(v, Model) else v
    return DesignResult(_call("design", **args))


def fit(file, out=None, model=None, quick=False, threads=1, topologies=None, propose=0, single=False, force=False):
    """fit a fit file (`fingercap fit FILE`): the free parameters of its base model (or model) to its
    data, cross-validated, into out (default: a new temporary folder); quick: a reduced fit; propose N:
    the next experiment's N most informative loadings (single: single-tendon loads at round weights)"""
    args = {"file": os.fspath(file), "out": _out(out, "fit"), "force": int(bool(force)), "quick": int(bool(quick)),
            "threads": int(threads), "propose": int(propose), "single": int(bool(single))}
    if model is not None:
        args["model"] = model.path if isinstance(model, Model) else model
    if topologies:
        args["topologies"] = topologies if isinstance(topologies, str) else ",".join(topologies)
    return FitResult(_call("fit", **args))


def population(file, out=None, threads=0, force=False):
    """run a population file (`fingercap population FILE`) into out (default: a new temporary
    folder); threads 0: the file's; the tables do not depend on the threads"""
    return PopulationResult(_call("population", file=os.fspath(file), out=_out(out, "population"),
                                  force=int(bool(force)), threads=int(threads)))


class Model:
    """A parameter set: a built-in one (human, brook, vc1998, act), a shipped one by name (edc_eip,
    act-fit, ...) or any parameter file by its path (the params.ini a fit writes)."""

    def __init__(self, name):
        name = os.fspath(name)
        if os.sep in name or name.endswith(".ini"):
            if not os.path.exists(name):
                raise Error("model '%s': no such parameter file" % name)
            name = os.path.abspath(name)
        self.name = name
        self.path = name
        self.info = _call("model", model=name)["model"]
        self.tendons = [t["name"] for t in self.info["tendons"]]
        self.max_force_N = np.array([t["max_force_N"] for t in self.info["tendons"]])
        self.checksum = self.info["checksum"]

    @classmethod
    def builtin(cls, name="human"):
        return cls(name)

    @classmethod
    def load(cls, name_or_path):
        """a parameter set: a shipped one by name, or any parameter file by its path"""
        return cls(name_or_path)

    def map(self, out=None, mcp=None, pip=None, step=None, dip=None, set=None, without=None, contact=None,
            threads=None, compare=None, force=False):
        """the force map over a grid of postures (`fingercap map`), into out (default: a new temporary
        folder): mcp and pip ranges "LO..HI" or (lo, hi) in degrees (default -30..90, 0..110), step in
        degrees (5), dip "ratio:R" or "fixed:DEG" (ratio 2/3), set "static" (the exact static set,
        default) or "compliant", without the tendons taken out, contact "pin" or "weld" (compliant)"""
        args = {"model": self.name, "out": _out(out, "map"), "force": int(bool(force))}
        for k, v in (("mcp", mcp), ("pip", pip)):
            if v is not None:
                args[k] = v if isinstance(v, str) else "%g..%g" % tuple(v)
        for k, v in (("step", step), ("dip", dip), ("set", set), ("contact", contact), ("threads", threads),
                     ("compare", compare)):
            if v is not None:
                args[k] = v
        if without:
            args["without"] = without if isinstance(without, str) else ",".join(without)
        return MapResult(_call("map", **args))

    def design(self, file, **kw):
        """fingercap.design(file) on this model"""
        return design(file, model=self, **kw)

    def params(self):
        """the model's tendons, their maximal forces, the ranges and rest angles (degrees)"""
        return dict(self.info)

    def solve(self, start=None, lock=False, contact=None, friction=False, **tendons):
        """the steady state: TENDON=SPEC for each tendon given ("pull:5", "weight:10", "soft",
        "hard", "free"); start a posture name or four angles; contact None, "pin", "weld" or
        "plane:NX,NY,NZ"; lock holds the posture at start"""
        for name, flag in (("lock", lock), ("friction", friction)):
            if not isinstance(flag, bool):
                raise TypeError("%s: expected True or False, not %r" % (name, flag))
        unknown = [t for t in tendons if t not in self.tendons]
        if unknown:
            raise TypeError("solve: %s %s not a tendon of model %s (%s); the model is the Model's: "
                            "Model.load(...) for another" % (", ".join(unknown), "is" if len(unknown) == 1 else "are",
                                                             self.name, " ".join(self.tendons)))
        args = {"model": self.name, "geometry": 0}  # the state alone: not the page's drawing data
        if start is not None:
            args["from"] = _posture(start)
        if lock:
            args["lock"] = 1
        if contact:
            args["contact"] = contact
        if friction:
            args["friction"] = 1
        for t, spec in tendons.items():
            args[t] = spec
        doc = _call("solve", **args)
        if not doc.get("converged", False):
            raise NotConverged("solve did not converge (%s, residual %g): no result is reported" % (doc.get("status"), doc.get("residual", float("nan"))))
        return State(doc)

    def solve_many(self, weights, start=None, threads=1):
        """many steady states in one call, on threads inside the library (the solver's speed, with
        no call per solve): weights is an (n, len(self.tendons)) array of hanging weights in N, in
        the model's tendon order, NaN leaving a tendon soft, or a dict {tendon: n values} (the
        tendons not named soft); the finger free, from start (a posture name or four angles;
        None: the model's rest). Returns (q_deg (n, 4): ab, mcp, pip, dip; tip_mm (n, 3), base
        frame; converged (n,) bools), each row the same numbers as solve(TENDON="weight:W", ...)
        whatever the number of threads"""
        if isinstance(weights, dict):
            unknown = [t for t in weights if t not in self.tendons]
            if unknown:
                raise TypeError("solve_many: %s not a tendon of model %s (%s)" % (", ".join(unknown), self.name,
                                                                                 " ".join(self.tendons)))
            cols = {t: np.asarray(v, dtype=float).ravel() for t, v in weights.items()}
            n = max((len(v) for v in cols.values()), default=0)
            if any(len(v) != n for v in cols.values()):
                raise ValueError("solve_many: every tendon's weights need the same length")
            w = np.full((n, len(self.tendons)), np.nan)
            for t, v in cols.items():
                w[:, self.tendons.index(t)] = v
        else:
            w = np.array(weights, dtype=float, order="C", copy=True)
            if w.ndim != 2 or w.shape[1] != len(self.tendons):
                raise ValueError("solve_many: weights must be (n, %d), one column a tendon (%s)" % (
                    len(self.tendons), " ".join(self.tendons)))
        if not isinstance(threads, int) or isinstance(threads, bool) or not 1 <= threads <= 256:
            raise TypeError("threads: expected a whole number 1..256")
        w = np.ascontiguousarray(w, dtype=float)
        n = w.shape[0]
        q = np.zeros((n, 4))
        tip = np.zeros((n, 3))
        conv = np.zeros(n, dtype=np.intc)
        err = ctypes.create_string_buffer(1500)
        start_arg = _posture(start).encode() if start is not None else None
        rc = _lib.fingercap_solve_many(_Context.get(), self.name.encode(), start_arg, n, len(self.tendons),
                                       w.ctypes.data, threads, q.ctypes.data, tip.ctypes.data, conv.ctypes.data,
                                       err, len(err))
        if rc not in (0, 3):  # FINGERCAP_OK, FINGERCAP_ENOCONV (the rows say which)
            raise Error(err.value.decode() or _lib.fingercap_strerror(rc).decode())
        return q, tip, conv.astype(bool)

    def forces(self, posture, contact="pin", which="both", without=None, bounds=None, kenv=None, exact=True,
               threads=2):
        """the feasible fingertip force sets at a posture (a name or four angles), in newtons, base
        frame: contact "pin" (default) or "weld"; which "both" (default), "compliant" or "torque_map"
        (only the sets asked for are computed; the others are None); exact: the static set's strict
        maxima exact over the slack patterns (True, the default: most of the call's time; they come
        with "both" and "torque_map"); without: tendons taken out (paralysed: their tension
        held at the 1 mN floor), a list or "LUM,DI,PI", as `fingercap forces --without`; bounds: each
        tendon's tension range in N, {"FDP": (0, 20), "DI": (None, 5)} (None: the floor, or the maximal
        force), as a `--bounds` file's TENDON_min_N and TENDON_max_N; kenv: the contact's stiffness in
        N/mm (default the model's), as `--kenv`; threads: 2 (default) runs the call's independent parts
        side by side (the linear sets beside the slack-pattern search, then one part of the exact
        maxima each), 1 on the calling thread alone; the answers are the same to the bit"""
        if not isinstance(exact, bool):
            raise TypeError("exact: expected True or False")
        args = {"model": self.name, "posture": _posture(posture), "contact": contact, "set": which,
                "exact": 1 if exact else 0, "threads": int(threads)}
        if kenv is not None:
            args["kenv"] = kenv
        if without:
            args["without"] = without if isinstance(without, str) else ",".join(without)
        for t, (lo, hi) in (bounds or {}).items():
            if lo is not None:
                args["%s_min_N" % t] = lo
            if hi is not None:
                args["%s_max_N" % t] = hi
        return Forces(_call("forces", **args))

    def coupling(self, fingers=20, seed=1, arm_sd=0.2, stiff_sd=0.14, arm_pm=0.0, stiff_pm=0.0, steps=60):
        """the PIP:DIP coupling of fingers perturbed around this one (finger 0 the nominal one): by
        default every moment arm scaled by exp(arm_sd z) and every joint stiffness by
        exp(stiff_sd z), z standard normal, so that no arm changes sign; arm_pm > 0 (mm) or
        stiff_pm > 0 (N mm/rad) adds U(-pm, pm) instead"""
        return Coupling(_call("coupling", model=self.name, fingers=int(fingers), seed=int(seed), arm_sd=arm_sd, stiff_sd=stiff_sd,
                              arm_pm=arm_pm, stiff_pm=stiff_pm, steps=int(steps)))

    def reach(self, samples=1000):
        """the reachable (PIP, DIP) region of the free finger from Sobol tension samples"""
        return Reach(_call("reach", model=self.name, samples=int(samples)))
