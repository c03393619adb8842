#!/usr/bin/env python3
"""Exit 0 when two navmc HDF5 files are bit for bit the same, dataset by dataset
and attribute by attribute, except the attributes that record when and how fast
the run went (`created`, `run_time`, `trials_per_second`). Else print the first
difference and exit 1.
  usage: compare_h5.py A.h5 B.h5 [--root-attrs-ignored a,b,...]
--root-attrs-ignored also skips those attributes of the root group (an
interrupted run against a complete run over the same trials: `complete`,
`trials_requested` and the scenario's `trials` differ, the statistics must not)."""
import sys

import h5py
import numpy as np

IGNORED = {"created", "run_time", "trials_per_second"}


def attrs(obj, extra=()):
    return {k: obj.attrs[k] for k in obj.attrs if k not in IGNORED and k not in extra}


def same_value(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    if a.dtype.kind == "O":  # variable-length strings
        return a.tolist() == b.tolist()
    return a.tobytes() == b.tobytes()  # bitwise: NaN payloads and signed zeros too


def objects(f):
    names = []
    f.visit(names.append)
    return names


def main(path_a, path_b, root_ignored=()):
    with h5py.File(path_a, "r") as a, h5py.File(path_b, "r") as b:
        na, nb = objects(a), objects(b)
        if na != nb:
            only = sorted(set(na) ^ set(nb))
            print(f"objects differ: {only[:5] or 'order'}")
            return 1
        checked = 0
        for name in [""] + na:
            oa, ob = (a[name], b[name]) if name else (a, b)
            extra = root_ignored if not name else ()
            aa, ab = attrs(oa, extra), attrs(ob, extra)
            if sorted(aa) != sorted(ab):
                print(f"/{name}: attribute names differ: {sorted(set(aa) ^ set(ab))}")
                return 1
            for k in aa:
                if not same_value(aa[k], ab[k]):
                    print(f"/{name}: attribute {k} differs: {repr(aa[k])[:120]} vs {repr(ab[k])[:120]}")
                    return 1
            if isinstance(oa, h5py.Dataset):
                if not same_value(oa[()], ob[()]):
                    print(f"/{name}: dataset differs")
                    return 1
                checked += 1
        if checked == 0:
            print("no datasets compared")
            return 1
        print(f"identical: {checked} datasets and their attributes ({path_a} = {path_b})")
        return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    ignored = ()
    if len(args) == 4 and args[2] == "--root-attrs-ignored":
        ignored = tuple(args[3].split(","))
        args = args[:2]
    if len(args) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(args[0], args[1], ignored))
