#!/usr/bin/env python3
"""Writes the .npy fixtures of the np.save'd-dict reader (src/core/npy_dict.hpp) and expected.json.

Run with a python3 that has numpy (Debian python3-numpy 1.24 wrote the committed files):
    /usr/bin/python3 tests/data/mvp-npy/make_files.py            # rewrites the files here
    /usr/bin/python3 tests/data/mvp-npy/make_files.py --check    # writes them to a temporary folder and
                                                                  # compares byte for byte (exit 1 if they
                                                                  # differ, 77 without numpy)
Every file is what the MVCTrack release's generator writes for one scan,
np.save(path, {'virtual_points': float32 (M, 14), 'real_points': float32 (K, 15),
'real_points_indice': int64 (K,)}), or a variant of it (README.md beside this script). The values
come from a seeded generator; expected.json holds every array of every file in C order, with its
shape and dtype, and the names of the other keys.
"""
import io
import json
import os
import pickle
import sys
import tempfile
import types

try:
    import numpy as np
except ImportError:
    print("make_files.py: numpy is not installed (apt-get install python3-numpy)", file=sys.stderr)
    sys.exit(77)

HERE = os.path.dirname(os.path.abspath(__file__))


def release_dict(m, k, dtype=np.float32, seed=0):
    """The release's three arrays, M virtual and K real points, from a seeded generator."""
    rng = np.random.default_rng(seed)
    virtual = rng.standard_normal((m, 14)).astype(dtype)
    virtual[:, 3:13] = 0
    virtual[np.arange(m), 3 + np.arange(m) % 10] = 1  # one-hot of the label
    virtual[:, 13] = rng.uniform(0.3, 1.0, m)           # mask score
    real = rng.standard_normal((k, 15)).astype(dtype)
    indices = rng.integers(0, 34688, k).astype(np.int64)
    return {"virtual_points": virtual, "real_points": real, "real_points_indice": indices}


def npy_bytes(obj, version=None, protocol=3):
    """np.save's bytes for obj, with numpy's own header writer; the pickle protocol numpy uses is 3,
    any other is written by pickle.dump after the same header (np.lib.format.write_array passes
    protocol=3 itself, so it cannot take another through pickle_kwargs)."""
    arr = np.asanyarray(obj)
    f = io.BytesIO()
    if protocol == 3:
        np.lib.format.write_array(f, arr, version=version, allow_pickle=True)
    else:
        np.lib.format._write_array_header(f, np.lib.format.header_data_from_array_1_0(arr), version)
        pickle.dump(arr, f, protocol=protocol)
    return f.getvalue()


def numpy2_bytes(obj):
    """The same pickle as numpy 2.x writes it. numpy 1.24 cannot: numpy 2 moved numpy.core to
    numpy._core, so its reductions name numpy._core.multiarray._reconstruct and
    numpy._core.multiarray.scalar. A pickler whose reducer_override returns numpy's own reduction
    with the callable replaced by a forwarding function that lives in a stand-in module
    numpy._core.multiarray writes exactly those names; the rest of the bytes are numpy's."""
    core = types.ModuleType("numpy._core")
    multiarray = types.ModuleType("numpy._core.multiarray")
    core.multiarray = multiarray
    renamed = {}
    for name, target in (("_reconstruct", np.core.multiarray._reconstruct), ("scalar", np.core.multiarray.scalar)):
        def forward(*args, _target=target):
            return _target(*args)
        forward.__module__, forward.__name__, forward.__qualname__ = "numpy._core.multiarray", name, name
        setattr(multiarray, name, forward)
        renamed[target] = forward
    saved = {n: sys.modules.get(n) for n in ("numpy._core", "numpy._core.multiarray")}
    sys.modules.update({"numpy._core": core, "numpy._core.multiarray": multiarray})
    try:
        class Numpy2Pickler(pickle.Pickler):
            def reducer_override(self, o):
                if isinstance(o, (np.ndarray, np.generic)):
                    rv = o.__reduce__()
                    return (renamed[rv[0]],) + tuple(rv[1:])
                return NotImplemented

        arr = np.asanyarray(obj)
        f = io.BytesIO()
        np.lib.format._write_array_header(f, np.lib.format.header_data_from_array_1_0(arr), None)
        Numpy2Pickler(f, protocol=3).dump(arr)
        data = f.getvalue()
        assert b"numpy._core.multiarray" in data and b"numpy.core" not in data
        loaded = np.load(io.BytesIO(data), allow_pickle=True).item()  # the stand-in resolves the names
        assert loaded.keys() == obj.keys()
        return data
    finally:
        for n, m in saved.items():
            if m is None:
                del sys.modules[n]
            else:
                sys.modules[n] = m


def files():
    """name -> (bytes, the dict written)."""
    out = {}
    base = release_dict(5, 4)
    out["release.npy"] = base
    out["float64.npy"] = release_dict(5, 4, np.float64, seed=1)
    out["fortran.npy"] = {k: np.asfortranarray(v) for k, v in release_dict(5, 4, seed=2).items()}
    out["missing_key.npy"] = {k: v for k, v in release_dict(3, 2, seed=3).items() if k != "real_points_indice"}
    extra = release_dict(2, 2, seed=4)
    extra.update({"name": "n015-2018-07-24-11-22-45+0800__LIDAR_TOP", "count": 7, "items": [1, 2.5, "x", None, True, (1, 2), {"a": b"z"}],
                  "score": np.float32(0.5), "frame": np.int64(-3)})
    out["extra_keys.npy"] = extra
    out["empty.npy"] = release_dict(0, 0, seed=5)
    rng = np.random.default_rng(6)
    dtypes = {code: rng.integers(np.iinfo(code).min, np.iinfo(code).max, 3, dtype=code, endpoint=True)
              for code in ("i1", "i2", "i4", "u1", "u2", "u4")}
    dtypes["i8"] = np.array([-(2**53), 2**53, -1], dtype="<i8")
    dtypes["u8"] = np.array([0, 2**53, 12345], dtype="<u8")
    dtypes["b1"] = np.array([True, False, True])
    dtypes[">f4"] = rng.standard_normal((2, 3)).astype(">f4")
    dtypes[">f8"] = rng.standard_normal(3).astype(">f8")
    dtypes[">i8"] = np.array([-5, 7, 2**40], dtype=">i8")
    dtypes["f4_3d"] = np.asfortranarray(rng.standard_normal((2, 3, 4)).astype("<f4"))
    dtypes["scalar0d"] = np.array(2.5, dtype="<f8")
    out["dtypes.npy"] = dtypes
    written = {}
    for name, d in out.items():
        written[name] = (npy_bytes(d), d)
    written["version2.npy"] = (npy_bytes(base, version=(2, 0)), base)
    written["version3.npy"] = (npy_bytes(base, version=(3, 0)), base)
    for p in (2, 4, 5):
        written[f"protocol{p}.npy"] = (npy_bytes(base, protocol=p), base)
    fortran = out["fortran.npy"]
    written["protocol5_fortran.npy"] = (npy_bytes(fortran, protocol=5), fortran)
    written["protocol2_extra_keys.npy"] = (npy_bytes(extra, protocol=2), extra)
    written["protocol2_empty.npy"] = (npy_bytes(out["empty.npy"], protocol=2), out["empty.npy"])
    written["numpy2.npy"] = (numpy2_bytes(extra), extra)
    return written


def expected(written):
    result = {}
    for name, (data, d) in sorted(written.items()):
        loaded = np.load(io.BytesIO(data), allow_pickle=True).item() if name != "numpy2.npy" else d
        assert loaded.keys() == d.keys()
        arrays, other = {}, []
        for key, value in sorted(d.items()):
            if isinstance(value, np.ndarray):
                arrays[key] = {"shape": list(value.shape), "kind": value.dtype.kind, "item_bytes": value.dtype.itemsize,
                               "values": [float(v) for v in np.ascontiguousarray(value).ravel(order="C")]}
            else:
                other.append(key)
        result[name] = {"arrays": arrays, "other_keys": other}
    return json.dumps(result, indent=1, sort_keys=True) + "\n"


def write_all(folder):
    written = files()
    for name, (data, _) in written.items():
        with open(os.path.join(folder, name), "wb") as f:
            f.write(data)
    with open(os.path.join(folder, "expected.json"), "w") as f:
        f.write(expected(written))
    return sorted(written) + ["expected.json"]


def main():
    if sys.argv[1:] == ["--check"]:
        if not np.__version__.startswith("1."):
            print(f"make_files.py --check: skipped, numpy {np.__version__} is not 1.x (numpy 2 pickles name numpy._core)")
            return 77
        with tempfile.TemporaryDirectory() as tmp:
            names = write_all(tmp)
            differ = [n for n in names if open(os.path.join(tmp, n), "rb").read() != open(os.path.join(HERE, n), "rb").read()]
        if differ:
            print("make_files.py --check: these differ from the committed files: " + " ".join(differ), file=sys.stderr)
            return 1
        print(f"make_files.py --check: {len(names)} files identical (numpy {np.__version__})")
        return 0
    if sys.argv[1:]:
        print("usage: make_files.py [--check]", file=sys.stderr)
        return 2
    for name in write_all(HERE):
        print(name, os.path.getsize(os.path.join(HERE, name)), "bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
