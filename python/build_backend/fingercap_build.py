"""fingercap_build: the PEP 517 backend of the Python package, with nothing to install first (so
`pip install ./python` works offline). It builds one pure-Python wheel: the package, and
fingercap/_where.py, which records where this source tree's library is (build/src/libfingercap.so),
so that the installed package finds the in-tree library when no installed one is asked for."""
import base64
import hashlib
import os
import zipfile

NAME, VERSION = "fingercap", "0.1.0"
HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.join(HERE, "..")  # python/
TREE = os.path.join(PKG, "..")  # the source tree
DIST = "%s-%s.dist-info" % (NAME, VERSION)


def _metadata():
    readme = os.path.join(PKG, "README.md")
    text = open(readme).read() if os.path.exists(readme) else ""
    return ("Metadata-Version: 2.1\nName: %s\nVersion: %s\nSummary: the tendon model of the index finger\n"
            "Requires-Python: >=3.9\nRequires-Dist: numpy\nDescription-Content-Type: text/markdown\n\n%s"
            % (NAME, VERSION, text))


def _files():
    """(path in the wheel, bytes): the package's modules and the generated _where.py"""
    out = []
    src = os.path.join(PKG, NAME)
    for f in sorted(os.listdir(src)):
        if f.endswith(".py") and f != "_where.py":
            out.append(("%s/%s" % (NAME, f), open(os.path.join(src, f), "rb").read()))
    lib = os.path.abspath(os.path.join(TREE, "build", "src", "libfingercap.so"))
    where = "# made by the build: this source tree's library, used when no other is found\nTREE_LIB = %r\n" % (
        lib if os.path.exists(lib) else None)
    out.append(("%s/_where.py" % NAME, where.encode()))
    return out


def _record_line(path, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return "%s,sha256=%s,%d" % (path, digest, len(data))


def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    d = os.path.join(metadata_directory, DIST)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "METADATA"), "w") as f:
        f.write(_metadata())
    return DIST


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    name = "%s-%s-py3-none-any.whl" % (NAME, VERSION)
    files = _files()
    files.append(("%s/METADATA" % DIST, _metadata().encode()))
    files.append(("%s/WHEEL" % DIST, b"Wheel-Version: 1.0\nGenerator: fingercap_build\nRoot-Is-Purelib: true\nTag: py3-none-any\n"))
    record = "\n".join([_record_line(p, d) for p, d in files] + ["%s/RECORD,," % DIST]) + "\n"
    files.append(("%s/RECORD" % DIST, record.encode()))
    with zipfile.ZipFile(os.path.join(wheel_directory, name), "w", zipfile.ZIP_DEFLATED) as z:
        for p, d in files:
            z.writestr(zipfile.ZipInfo(p, date_time=(2026, 1, 1, 0, 0, 0)), d)
    return name


def get_requires_for_build_sdist(config_settings=None):
    return []


def build_sdist(sdist_directory, config_settings=None):
    import tarfile
    name = "%s-%s" % (NAME, VERSION)
    path = os.path.join(sdist_directory, name + ".tar.gz")
    with tarfile.open(path, "w:gz") as t:
        for f in ("pyproject.toml", "README.md"):
            if os.path.exists(os.path.join(PKG, f)):
                t.add(os.path.join(PKG, f), arcname="%s/%s" % (name, f))
        t.add(os.path.join(PKG, NAME), arcname="%s/%s" % (name, NAME), filter=lambda i: None if "__pycache__" in i.name else i)
        t.add(HERE, arcname="%s/build_backend" % name, filter=lambda i: None if "__pycache__" in i.name else i)
    return os.path.basename(path)
