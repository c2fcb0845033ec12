#!/usr/bin/env python3
"""Compares two output snapshots of scripts/snapshot-outputs.sh, bit for bit.

HDF5 files: every group, dataset (dtype, shape, chunking, raw bytes) and attribute must be
equal, except the attributes that record how long a run took (`wall_time`). Text and JSON
files: equal after dropping the lines that report wall-clock times. Exits 1 on any difference
and lists them.

Usage: python3 scripts/compare-outputs.py BEFORE AFTER
"""
import os
import re
import sys

import h5py
import numpy as np

TIMING_ATTRIBUTES = {"wall_time"}
TIMING_LINE = re.compile(r"(wall[ _]time|took|\bin [0-9.]+ ?(s|ms)\b|[0-9.]+ s wall|elapsed|[0-9.]+ ?ms\b|steps/s)", re.I)


def canonical(value):
    """Bytes of a value; strings and arrays of strings (object arrays, whose raw bytes are
    pointers) by their text."""
    if isinstance(value, (str, bytes)):
        return value.encode() if isinstance(value, str) else value
    array = np.asarray(value)
    if array.dtype.kind == "O":
        return repr(array.tolist()).encode()
    return array.dtype.str.encode() + repr(array.shape).encode() + array.tobytes()


def h5_items(path):
    items = {}
    with h5py.File(path, "r") as f:
        def attrs(obj):
            out = {}
            for k, v in obj.attrs.items():
                if k in TIMING_ATTRIBUTES:
                    continue
                out[k] = canonical(v)
            return out

        items["/"] = ("group", attrs(f))

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                data = obj[()]
                raw = canonical(data)
                items[name] = ("dataset", str(obj.dtype), obj.shape, obj.chunks, raw, attrs(obj))
            else:
                items[name] = ("group", attrs(obj))

        f.visititems(visit)
    return items


def text_lines(path, root):
    """The lines of a text output without timing lines, the snapshot's folder written as DIR."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read().replace(os.path.abspath(root), "DIR").replace(root, "DIR")
    return [l for l in text.splitlines() if not TIMING_LINE.search(l)]


def main():
    before, after = sys.argv[1], sys.argv[2]
    differences = []
    compared = 0
    for root, _, files in os.walk(before):
        for name in sorted(files):
            a = os.path.join(root, name)
            rel = os.path.relpath(a, before)
            b = os.path.join(after, rel)
            if rel == "commands.log":
                continue
            if not os.path.exists(b):
                differences.append(f"{rel}: missing in {after}")
                continue
            compared += 1
            if name.endswith(".h5"):
                ia, ib = h5_items(a), h5_items(b)
                for key in sorted(set(ia) | set(ib)):
                    if key not in ib:
                        differences.append(f"{rel}:{key}: missing after")
                    elif key not in ia:
                        differences.append(f"{rel}:{key}: new after")
                    elif ia[key] != ib[key]:
                        differences.append(f"{rel}:{key}: differs")
            elif name.endswith((".png", ".svg")):
                with open(a, "rb") as fa, open(b, "rb") as fb:
                    if fa.read() != fb.read():
                        differences.append(f"{rel}: plot differs")
            else:
                la, lb = text_lines(a, before), text_lines(b, after)
                if la != lb:
                    first = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), min(len(la), len(lb)))
                    differences.append(f"{rel}: differs from line {first + 1}: "
                                       f"{la[first] if first < len(la) else '<end>'!r} / "
                                       f"{lb[first] if first < len(lb) else '<end>'!r}")
    for root, _, files in os.walk(after):
        for name in files:
            rel = os.path.relpath(os.path.join(root, name), after)
            if not os.path.exists(os.path.join(before, rel)):
                differences.append(f"{rel}: new in {after}")
    for d in differences:
        print(d)
    print(f"{compared} files compared, {len(differences)} differences")
    sys.exit(1 if differences else 0)


if __name__ == "__main__":
    main()
