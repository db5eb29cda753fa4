"""Exit 1 unless two HDF5 files hold the same groups, datasets and attributes, bit for bit.

Usage: same_h5.py A B   (values compared as bytes with their dtype and shape; object
modification times, which HDF5 keeps in the headers, are not compared)
"""
import sys

import h5py
import numpy as np


def items(path):
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            attrs = {k: np.asarray(v) for k, v in obj.attrs.items()}
            value = np.asarray(obj[()]) if isinstance(obj, h5py.Dataset) else None
            out[name] = (attrs, value)
        out["/"] = ({k: np.asarray(v) for k, v in f.attrs.items()}, None)
        f.visititems(visit)
    return out


def same(x, y):
    if x is None or y is None:
        return x is None and y is None
    return x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()


a, b = items(sys.argv[1]), items(sys.argv[2])
problems = sorted(set(a) ^ set(b))
for name in sorted(set(a) & set(b)):
    (attrs_a, value_a), (attrs_b, value_b) = a[name], b[name]
    if not same(value_a, value_b):
        problems.append(name)
    if set(attrs_a) != set(attrs_b) or any(not same(attrs_a[k], attrs_b[k]) for k in attrs_a):
        problems.append(name + " (attributes)")
if problems:
    sys.exit(f"{sys.argv[1]} and {sys.argv[2]} differ in: {', '.join(problems)}")
