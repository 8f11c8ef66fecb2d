"""The Python package against the command line: every call's numbers equal what `fingercap ...
--json` prints for the same inputs."""
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import sys
sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import fingercap  # noqa: E402

EXE = os.environ.get("FINGERCAP", os.path.join(os.path.dirname(__file__), "..", "..", "fingercap"))


def cli(*args):
    return json.loads(subprocess.run([EXE, *args], check=True, capture_output=True, text=True).stdout)


def test_version():
    assert fingercap.version() == cli("solve", "--json")["fingercap"]


@pytest.mark.parametrize("model,start,contact,specs", [
    ("human", "flexed", None, {"FDP": "weight:10"}),
    ("human", "flexed", "pin", {"FDP": "weight:20", "DI": "weight:5"}),
    ("brook", "0,45,45,10", "weld", {"ED": "pull:2", "FDS": "weight:8"}),
    ("vc1998", None, None, {"DI": "weight:10", "ED": "weight:6"}),
])
def test_solve_equals_cli(model, start, contact, specs):
    m = fingercap.Model.builtin(model)
    s = m.solve(start=start, contact=contact, **specs)
    args = ["solve", "--model", model, "--json"] + (["--from", start] if start else []) + (["--contact", contact] if contact else [])
    args += ["%s=%s" % kv for kv in specs.items()]
    ref = cli(*args)
    np.testing.assert_allclose(s.angles_deg, [ref["q_deg"][j] for j in fingercap.JOINTS], atol=1e-9)
    np.testing.assert_allclose(s.tensions, [ref["tension_N"][e] for e in s.elements], atol=1e-9)
    np.testing.assert_allclose(s.slack_mm, [ref["slack_mm"][e] for e in s.elements], atol=1e-9)
    assert s.moment_arms_mm.shape == (len(s.elements), 4)
    assert s.moment_arms_mm[s.elements.index("P"), 1] == pytest.approx(ref["moment_arm_mm"]["P"]["mcp"])
    if contact:
        np.testing.assert_allclose(s.tip_force_N, ref["tip_force_N"]["base"], atol=1e-9)
    else:
        assert s.tip_force_N is None
    # and the command it reports is that solve
    assert s.command.startswith("fingercap solve")


def test_locked_reactions_balance():
    m = fingercap.Model.builtin("human")
    s = m.solve(start="flexed", lock=True, ED="weight:10", DI="weight:5")
    ref = cli("solve", "--lock", "flexed", "ED=weight:10", "DI=weight:5", "--json")
    np.testing.assert_allclose(s.reactions_Nmm, [ref["reaction_Nmm"][j] for j in fingercap.JOINTS], atol=1e-9)
    np.testing.assert_allclose(s.angles_deg, [0, 45, 45, 10], atol=1e-12)


def test_forces_equal_cli():
    m = fingercap.Model.builtin("human")
    f = m.forces("flexed", contact="pin")
    ref = cli("forces", "--posture", "flexed", "--contact", "pin", "--samples", "1", "--json")
    assert f.compliant.volume_N3 == pytest.approx(ref["compliant"]["volume_N3"], rel=1e-9)
    assert f.compliant.max_strict_N["palmar"] == pytest.approx(ref["compliant"]["max_strict_N"]["palmar"]["force"], rel=1e-9)
    assert f.compliant.vertices_N.shape[1] == 3 and len(f.compliant.vertices_N) >= 8
    # every vertex of the compliant set is inside its own support bounds
    assert f.compliant.vertices_N[:, 0].max() <= f.compliant.support_N["+x"] + 1e-9
    assert f.torque_map is not None and f.torque_map.volume_N3 > 0
    # the exact static maxima are the command line's, with their slack elements and tensions; at
    # this posture the exact palmar maximum is above the torque map's
    ex = ref["exact"]["max_strict_N"]
    for d in ("palmar", "dorsal", "radial", "ulnar", "distal", "proximal"):
        assert f.exact.max_strict_N[d] == pytest.approx(ex[d]["force"], rel=1e-9)
        assert f.exact.slack[d] == ex[d]["slack"]
        assert f.exact.tensions_N[d]["ED"] == pytest.approx(ex[d]["tensions_N"]["ED"], rel=1e-9)
    assert f.exact.max_strict_N["palmar"] > f.torque_map.max_strict_N["palmar"] + 0.1
    assert ref["exact"]["polytope"] and not f.exact.polytope and f.exact.vertices_N is None


def test_forces_computes_what_was_asked():
    """which and exact select the sets computed: each one asked for alone is the full call's, the
    others are None; the compliant set alone costs a fraction of the default call"""
    import time
    m = fingercap.Model.builtin("human")
    full = m.forces("flexed")
    comp = m.forces("flexed", which="compliant")
    assert comp.torque_map is None and comp.exact is None
    assert comp.compliant.volume_N3 == full.compliant.volume_N3
    tm = m.forces("flexed", which="torque_map", exact=False)
    assert tm.compliant is None and tm.exact is None
    assert tm.torque_map.volume_N3 == full.torque_map.volume_N3
    both = m.forces("flexed", exact=False)
    assert both.exact is None and both.compliant.volume_N3 == full.compliant.volume_N3
    assert m.forces("flexed", which="torque_map").exact.max_strict_N == full.exact.max_strict_N
    # one thread or two (the default): the same answers to the bit
    one = m.forces("flexed", threads=1)
    assert one.exact.max_strict_N == full.exact.max_strict_N and one.exact.slack == full.exact.slack
    assert (one.compliant.vertices_N == full.compliant.vertices_N).all()
    assert (one.torque_map.vertices_N == full.torque_map.vertices_N).all()
    with pytest.raises(TypeError):
        m.forces("flexed", exact="no")
    with pytest.raises(fingercap.Error, match="threads"):
        m.forces("flexed", threads=0)
    def best(**kw):
        t = []
        for _ in range(5):
            t0 = time.perf_counter()
            m.forces("flexed", **kw)
            t.append(time.perf_counter() - t0)
        return min(t)
    print("forces per call: default %.2f ms, compliant alone %.2f ms, sets without exact maxima %.2f ms"
          % (1e3 * best(), 1e3 * best(which="compliant"), 1e3 * best(exact=False)))


def test_solve_many_equals_solve():
    """the batched solve: each row the single solve's angles to the bit, on 1 and 2 threads, as an
    array or a dict; its throughput beside the single call's"""
    import time
    m = fingercap.Model.builtin("human")
    n = 200
    w = np.full((n, len(m.tendons)), np.nan)
    w[:, m.tendons.index("FDP")] = np.linspace(1, 30, n)
    w[:, m.tendons.index("ED")] = 2.0
    q1, tip, conv = m.solve_many(w, start="flexed")
    q2, _, _ = m.solve_many(w, start="flexed", threads=2)
    assert conv.all() and (q1 == q2).all()
    q3, _, _ = m.solve_many({"FDP": w[:, 0], "ED": w[:, 2]}, start="flexed")
    assert (q3 == q1).all()
    for i in (0, 57, 199):
        s = m.solve(start="flexed", FDP="weight:%.17g" % w[i, 0], ED="weight:2")
        assert list(s.angles_deg) == pytest.approx(list(q1[i]), abs=1e-6)  # the JSON's digits; to the bit in C
    with pytest.raises(ValueError):
        m.solve_many(np.zeros((3, 5)))
    with pytest.raises(TypeError):
        m.solve_many({"XYZ": [1.0]})
    with pytest.raises(fingercap.Error, match="row 1, tendon FDP"):
        m.solve_many([[0, 0, 0, 0, 0, 0], [-1, 0, 0, 0, 0, 0]])
    big = np.tile(w, (50, 1))  # 10^4 rows
    t0 = time.perf_counter()
    m.solve_many(big, start="flexed", threads=1)
    t_many = (time.perf_counter() - t0) / len(big)
    t0 = time.perf_counter()
    for i in range(200):
        m.solve(start="flexed", FDP="weight:%g" % w[i, 0], ED="weight:2")
    t_one = (time.perf_counter() - t0) / 200
    print("solve_many %.2f us a row (10^4 rows, 1 thread); solve from Python %.0f us a call" % (1e6 * t_many, 1e6 * t_one))


def test_forces_paralysed_equal_cli():
    """the intrinsics paralysed: the same sets as fingercap forces --without, and smaller than the whole finger's"""
    m = fingercap.Model.builtin("human")
    whole = m.forces("flexed")
    f = m.forces("flexed", without=["LUM", "DI", "PI"])
    ref = cli("forces", "--posture", "flexed", "--samples", "1", "--without", "LUM,DI,PI", "--json")
    assert f.compliant.volume_N3 == pytest.approx(ref["compliant"]["volume_N3"], rel=1e-9)
    assert f.compliant.volume_N3 < 0.8 * whole.compliant.volume_N3
    for d in ("palmar", "distal"):
        r = ref["exact"]["max_strict_N"][d]
        assert (f.exact.max_strict_N[d] is None) == (r is None)
        if r:
            assert f.exact.max_strict_N[d] == pytest.approx(r["force"], rel=1e-9)
            assert f.exact.tensions_N[d]["LUM"] == pytest.approx(0.001, abs=1e-9)
    assert "--without LUM,DI,PI" in f.command
    with pytest.raises(fingercap.Error, match="XYZ"):
        m.forces("flexed", without="XYZ")


def test_forces_bounds_equal_cli(tmp_path):
    """tension bounds: the same sets as a --bounds file gives"""
    m = fingercap.Model.builtin("human")
    b = tmp_path / "b.ini"
    b.write_text("[bounds]\nFDP_max_N = 20\nDI_min_N = 2\nDI_max_N = 10\n")
    f = m.forces("flexed", bounds={"FDP": (None, 20), "DI": (2, 10)})
    ref = cli("forces", "--posture", "flexed", "--samples", "1", "--bounds", str(b), "--json")
    assert f.compliant.volume_N3 == pytest.approx(ref["compliant"]["volume_N3"], rel=1e-9)
    assert f.exact.max_strict_N["palmar"] == pytest.approx(ref["exact"]["max_strict_N"]["palmar"]["force"], rel=1e-9)
    assert f.compliant.volume_N3 < m.forces("flexed").compliant.volume_N3
    with pytest.raises(fingercap.Error, match="FDP_max_N"):
        m.forces("flexed", bounds={"FDP": (None, 1e9)})
    k = m.forces("flexed", kenv=5)
    rk = cli("forces", "--posture", "flexed", "--samples", "1", "--kenv", "5", "--json")
    assert k.compliant.volume_N3 == pytest.approx(rk["compliant"]["volume_N3"], rel=1e-9)
    assert "--kenv 5" in k.command


def test_example_plots(tmp_path):
    out = tmp_path / "force_set.png"
    ex = os.path.join(os.path.dirname(__file__), "..", "examples", "plot_force_set.py")
    subprocess.run([sys.executable, ex, str(out)], check=True, capture_output=True)
    assert out.stat().st_size > 10000


def test_coupling_equals_cli():
    c = fingercap.Model.builtin("human").coupling(fingers=12, seed=3)
    ref = cli("coupling", "--fingers", "12", "--seed", "3", "--json")
    for k in ("slope_nominal", "slope_p5", "slope_median", "slope_p95"):
        assert getattr(c, k) == pytest.approx(ref[k], rel=1e-5)  # the command line prints 6 digits
    assert c.envelope.shape[1] == 7 and (c.envelope[:, 1] >= 1).all()
    # the default draw scales every arm log-normally: no sign turns; an absolute +-2 mm turns some
    # moment arms over (the smallest is 0.5 mm), and the command line agrees; +-0.4 mm none
    assert c.arm_sign_turned == ref["fingers_arm_sign_turned"] == 0
    assert c.stiffness_floored == ref["fingers_stiffness_floored"] == 0
    a = fingercap.Model.builtin("human").coupling(fingers=12, seed=3, arm_pm=2.0, stiff_pm=40.0, steps=10)
    aref = cli("coupling", "--fingers", "12", "--seed", "3", "--arm-pm", "2", "--stiff-pm", "40", "--steps", "10", "--json")
    assert a.arm_sign_turned == aref["fingers_arm_sign_turned"] and a.arm_sign_turned > 0
    assert fingercap.Model.builtin("human").coupling(fingers=6, seed=3, arm_pm=0.4, steps=10).arm_sign_turned == 0
    # the envelope is ordered: min <= p5 <= median <= p95 <= max at every PIP
    e = c.envelope
    assert (e[:, 2] <= e[:, 3] + 1e-9).all() and (e[:, 3] <= e[:, 4] + 1e-9).all() and (e[:, 4] <= e[:, 5] + 1e-9).all() and (e[:, 5] <= e[:, 6] + 1e-9).all()


def test_reach():
    r = fingercap.Model.builtin("human").reach(samples=500)
    assert r.points_deg.shape[1] == 2 and len(r.points_deg) > 400
    assert r.area_deg2 > 1000
    # the hull holds every point (PIP within the range of motion)
    assert r.points_deg[:, 0].min() >= -1e-9 and r.points_deg[:, 0].max() <= 110 + 1e-9


def test_params_and_shipped_models():
    m = fingercap.Model.load("edc_eip")
    ref = cli("solve", "--model", "edc_eip", "--json", "EDC=weight:5")
    assert m.tendons == list(ref["excursion_mm"].keys()) and "EIP" in m.tendons and len(m.tendons) == 7
    s = m.solve(EDC="weight:5", EIP="weight:4")
    assert np.isclose(s.tensions, 5).any() and np.isclose(s.tensions, 4).any()  # the two inputs' elements
    p = fingercap.Model.builtin("human").params()
    assert p["range_deg"]["pip"] == [0, 110]


def test_errors_are_raised_with_the_message():
    m = fingercap.Model.builtin("human")
    with pytest.raises(fingercap.Error, match="expected weight:N"):
        m.solve(FDP="weight:abc")
    with pytest.raises(TypeError, match="FPL is not a tendon of model human"):
        m.solve(FPL="pull:1")
    with pytest.raises(fingercap.Error, match="outside"):
        m.forces("0,45,45,300")
    with pytest.raises(fingercap.Error):
        fingercap.Model.load("../etc/passwd")


def test_threads_in_parallel_give_the_same_answers():
    m = fingercap.Model.builtin("human")
    loads = [2, 4, 6, 8, 10, 12]
    seq = [m.solve(start="flexed", contact="pin", FDP="weight:%d" % w).angles_deg for w in loads]
    par = [None] * len(loads)

    def work(i):
        par[i] = m.solve(start="flexed", contact="pin", FDP="weight:%d" % loads[i]).angles_deg

    ts = [threading.Thread(target=work, args=(i,)) for i in range(len(loads))]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for a, b in zip(seq, par):
        np.testing.assert_array_equal(a, b)


TOP = os.path.join(os.path.dirname(__file__), "..", "..")


def rows(path):
    """a table's rows without its comment (provenance) lines"""
    with open(path) as f:
        return [line for line in f if not line.startswith("#")]


def test_load_a_parameter_file_and_paralyse(tmp_path):
    """Model.load takes any parameter file (here the human set printed, then one joint stiffer): its
    answers are the command line's for the same file, paralysed force sets included"""
    p = tmp_path / "mine.ini"
    subprocess.run([EXE, "params", "--out", str(p)], check=True)
    text = p.read_text().replace("stiffness_Nmm_per_rad = 290", "stiffness_Nmm_per_rad = 400", 1)
    text = text.replace("name = human", "name = mine", 1)
    p.write_text(text)
    m = fingercap.Model.load(str(p))
    assert m.checksum != fingercap.Model.builtin("human").checksum
    s = m.solve(start="flexed", FDP="weight:10")
    ref = cli("solve", "--model", str(p), "--from", "flexed", "FDP=weight:10", "--json")
    np.testing.assert_allclose(s.angles_deg, [ref["q_deg"][j] for j in fingercap.JOINTS], atol=1e-9)
    f = m.forces("flexed", without="LUM,DI,PI")
    rf = cli("forces", "--model", str(p), "--posture", "flexed", "--samples", "1", "--without", "LUM,DI,PI", "--json")
    assert f.compliant.volume_N3 == pytest.approx(rf["compliant"]["volume_N3"], rel=1e-9)
    with pytest.raises(fingercap.Error, match="no such parameter file"):
        fingercap.Model.load(str(tmp_path / "none.ini"))


def test_fit_then_use_the_fitted_set(tmp_path):
    """fingercap.fit writes what fingercap fit writes, and its fitted set is a Model at once"""
    src = os.path.join(TOP, "analysis", "calibration", "act-fit.ini")
    r = fingercap.fit(src, out=tmp_path / "py", quick=True, threads=2)
    subprocess.run([EXE, "fit", src, "--quick", "--threads", "2", "--out", str(tmp_path / "cli")], check=True,
                   capture_output=True)
    assert rows(r.params) == rows(tmp_path / "cli" / "params.ini")
    assert "fitted" in r.parameters.columns and len(r.parameters) >= 1
    np.testing.assert_allclose(r.parameters["fitted"], fingercap.Table(str(tmp_path / "cli" / "parameters.csv"))["fitted"])
    f = r.model.forces("key_pinch", without=["LUM", "DI", "PI"])
    assert f.exact is not None and f.compliant.volume_N3 > 0
    assert r.model.checksum.startswith("fnv1a64:")


def test_map_design_population_equal_cli(tmp_path):
    m = fingercap.Model.builtin("human")
    mp = m.map(out=tmp_path / "map", step=30, without="LUM")
    subprocess.run([EXE, "map", "--step", "30", "--without", "LUM", "--out", str(tmp_path / "cmap")], check=True,
                   capture_output=True)
    assert rows(os.path.join(mp.out, "grid.csv")) == rows(tmp_path / "cmap" / "grid.csv")
    assert mp.palmar_N.shape == (len(mp.mcp_deg), len(mp.pip_deg)) == (5, 4)
    assert np.nanmax(mp.palmar_N) > 0
    dfile = os.path.join(TOP, "analysis", "design_key_pinch.ini")
    d = fingercap.design(dfile, out=tmp_path / "des")
    subprocess.run([EXE, "design", dfile, "--out", str(tmp_path / "cdes")], check=True, capture_output=True)
    assert rows(os.path.join(d.out, "design.csv")) == rows(tmp_path / "cdes" / "design.csv")
    assert "does not hold" in d.said and d.report
    assert set(d.design["alone_feasible"]) <= {0.0, 1.0}
    pfile = os.path.join(TOP, "analysis", "population_default.ini")
    p = fingercap.population(pfile, out=tmp_path / "pop")
    subprocess.run([EXE, "population", pfile, "--out", str(tmp_path / "cpop")], check=True, capture_output=True)
    assert rows(os.path.join(p.out, "percentiles.csv")) == rows(tmp_path / "cpop" / "percentiles.csv")
    assert "palmar_flexed" in list(p.percentiles["output"])
    with pytest.raises(fingercap.Error, match="out|file"):
        fingercap.population(os.path.join(TOP, "analysis", "design_key_pinch.ini"), out=tmp_path / "bad")


def test_help_says_units_and_defaults():
    doc = fingercap.Model.forces.__doc__
    assert "newtons" in doc and "default" in doc and "without" in doc
    assert "degrees" in fingercap.Model.map.__doc__


def test_arguments_checked():
    """an argument the call does not take is refused, not silently used: a model= among the tendons, a
    lock that is not a bool, a NUL in a value"""
    m = fingercap.Model.builtin("human")
    with pytest.raises(TypeError, match="not a tendon of model human"):
        m.solve(model="brook", FDP="weight:5")
    with pytest.raises(TypeError, match="lock: expected True or False"):
        m.solve(lock="no", FDP="weight:5")
    with pytest.raises(ValueError, match="NUL"):
        m.solve(FDP="weight:5\0junk")


def test_reach_hdf5_table_equals_csv(tmp_path):
    """reach --table hdf5: samples.h5 read with h5py holds the CSV's columns (the same values to the
    CSV's printed digits, in its order), their units, and the run's provenance"""
    import h5py  # Debian's python3-h5py (make deps)
    for table in ("csv", "hdf5"):
        subprocess.run([EXE, "reach", "--samples", "3000", "--table", table, "--out", str(tmp_path / table)],
                       check=True, capture_output=True)
    assert not (tmp_path / "hdf5" / "samples.csv").exists()
    lines = [l for l in open(tmp_path / "csv" / "samples.csv") if not l.startswith("#")]
    header = lines[0].strip().split(",")
    data = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    with h5py.File(tmp_path / "hdf5" / "samples.h5", "r") as f:
        g = f["samples"]
        assert sorted(g.keys()) == sorted(header)
        for i, name in enumerate(header):
            col = g[name][:]
            assert col.shape == (3000,)
            digits = 5 if name.startswith("tip_") else 6  # the CSV's %.6f and %.5f
            assert np.max(np.abs(col - data[:, i])) <= 0.51 * 10.0 ** -digits, name
        assert g["pip_deg"].attrs["units"] == b"deg" or g["pip_deg"].attrs["units"] == "deg"
        attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
        assert attrs["model"] == "human" and attrs["seed"] == 1
        assert attrs["params_checksum"].startswith("fnv1a64:")
        assert "--table hdf5" in attrs["command"]
