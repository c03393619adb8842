#!/usr/bin/env python3
"""Statistical comparison of two navmc run files of the same scenario and seed
whose arithmetic differs in the order of operations (not bit for bit): for
every error group, how far apart the ensemble RMS and the filter sigma are,
in standard errors of the RMS, and the largest relative difference of any
dataset. Exit 0 when every /errors/<q>/rms and /sigma element agrees within
`--se` standard errors (default 3) and the summary's diverged-trial counts
match; else print the worst element and exit 1.
  usage: compare_stats.py OLD.h5 NEW.h5 [--se 3]
The standard error of an RMS over n trials is taken as rms / sqrt(2 n) (the
normal-theory value for the RMS of zero-mean errors), a conservative yardstick
here: the two files hold the SAME trials (same seed), so a consistent pair
differs far less than that."""
import sys

import h5py
import numpy as np


def main(a_path, b_path, se_limit):
    worst = (0.0, "")
    worst_rel = (0.0, "")
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        n = int(a.attrs["trials"])
        if int(b.attrs["trials"]) != n:
            print(f"trials differ: {n} vs {int(b.attrs['trials'])}")
            return 1
        for q in a["errors"]:
            for what in ("rms", "sigma", "mean", "std"):
                x, y = a[f"errors/{q}/{what}"][()], b[f"errors/{q}/{what}"][()]
                if x.shape != y.shape:
                    print(f"/errors/{q}/{what}: shapes differ")
                    return 1
                scale = np.maximum(np.abs(x), np.abs(y))
                rel = np.where(scale > 0, np.abs(x - y) / np.where(scale > 0, scale, 1.0), 0.0)
                r = float(np.nanmax(rel)) if rel.size else 0.0
                if r > worst_rel[0]:
                    worst_rel = (r, f"/errors/{q}/{what}")
                if what in ("rms", "sigma"):
                    ref = a[f"errors/{q}/rms"][()]
                    se = ref / np.sqrt(2.0 * n)
                    z = np.where(se > 0, np.abs(x - y) / np.where(se > 0, se, 1.0), 0.0)
                    zmax = float(np.nanmax(z)) if z.size else 0.0
                    if zmax > worst[0]:
                        worst = (zmax, f"/errors/{q}/{what}")
        for k in ("diverged_trials",):
            if k in a["summary"].attrs and a["summary"].attrs[k] != b["summary"].attrs[k]:
                print(f"summary {k} differs: {a['summary'].attrs[k]} vs {b['summary'].attrs[k]}")
                return 1
    ok = worst[0] <= se_limit
    print(f"{'within' if ok else 'OUTSIDE'} {se_limit} standard errors: largest {worst[0]:.3g} SE at {worst[1] or '-'}; "
          f"largest relative difference {worst_rel[0]:.3g} at {worst_rel[1] or '-'} ({n} trials)")
    return 0 if ok else 1


if __name__ == "__main__":
    args = sys.argv[1:]
    se = 3.0
    if "--se" in args:
        i = args.index("--se")
        se = float(args[i + 1])
        del args[i:i + 2]
    if len(args) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(args[0], args[1], se))
