#!/usr/bin/env python3
"""Plot a navmc result file.

usage: navmc_plot.py RESULT.h5 [-o DIR] [--trials N] [--points]

The kind of file is detected from its contents:
  run    has /errors                (layout: analysis/io/run_file.hpp); with the optional
                                    /gnss group also gnss_dop.png and gnss_sky.png
  allan  has /tau and /gyro/adev    (/tau (M), /{gyro,accel}/{adev,theory} (M x 3))
  sweep  has /sweep/table           (a group of 1-D columns with attribute `varied`, or a
                                     compound dataset) and /points/NNN laid out like runs
  budget has /covariance and /budget (navmc budget; docs/COVARIANCE.md)
PNG files are written to DIR (default: RESULT_plots beside the input) and listed on
standard output, one per line. Exit status: 0 ok, 2 unknown file, 3 missing package.
"""

import argparse
import math
import os
import re
import sys


def _missing(package):
    print(f"navmc plot: missing Python package {package} (apt-get install {package})",
          file=sys.stderr)
    sys.exit(3)


try:
    import numpy as np
except ImportError:
    _missing("python3-numpy")
try:
    import h5py
except ImportError:
    _missing("python3-h5py")
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    _missing("python3-matplotlib")

DPI = 120
G0 = 9.80665  # standard gravity [m/s^2], for display in mg / ug
DEG = math.pi / 180.0

# Display conversions: (SI unit, group-name hint) -> (factor, display unit).
# Values are stored in SI; these make the axes readable.


def display_unit(units, name=""):
    name = name.lower()
    if units == "rad":
        return 1.0 / DEG, "deg"
    if units == "rad/s":
        return 3600.0 / DEG, "deg/h"
    if units == "m/s^2" and ("accel" in name or "bias" in name):
        return 1.0 / (1e-3 * G0), "mg"
    if units == "1" and ("scale" in name or "coupling" in name):
        return 1e6, "ppm"
    return 1.0, units


def attr_str(obj, key, default=None):
    if key not in obj.attrs:
        return default
    v = obj.attrs[key]
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, np.ndarray) and v.shape == ():
        v = v[()]
        if isinstance(v, bytes):
            return v.decode("utf-8", "replace")
    return str(v)


def attr_list(obj, key):
    """A string-array attribute (or a comma/space separated string) as a list of str."""
    if key not in obj.attrs:
        return []
    v = obj.attrs[key]
    if isinstance(v, (str, bytes)):
        s = v.decode() if isinstance(v, bytes) else v
        return [p for p in re.split(r"[,\s]+", s) if p]
    out = []
    for x in np.atleast_1d(v):
        out.append(x.decode() if isinstance(x, bytes) else str(x))
    return out


def attr_float(obj, key, default=float("nan")):
    if key not in obj.attrs:
        return default
    try:
        return float(np.asarray(obj.attrs[key]).reshape(-1)[0])
    except (TypeError, ValueError, IndexError):
        return default


def scenario_name(f, fallback):
    name = attr_str(f, "name")
    if name:
        return name
    yaml_text = attr_str(f, "scenario", "") or ""
    m = re.search(r"^name:\s*(.+?)\s*$", yaml_text, re.MULTILINE)
    if m:
        return m.group(1).strip().strip("'\"")
    return fallback


def time_axis(t):
    """Seconds -> (values, label) in s, min or h for readability."""
    t = np.asarray(t, dtype=float)
    span = np.nanmax(t) - np.nanmin(t) if t.size else 0.0
    if span > 3 * 3600:
        return t / 3600.0, "time [h]", 3600.0
    if span > 600:
        return t / 60.0, "time [min]", 60.0
    return t, "time [s]", 1.0


# The groups, their units and axes come from the file (/errors/<name>, written
# from engine/error_groups.hpp); default_axes only serves files without axes.
def default_axes(name, dim):
    if dim == 3 and name.endswith("_ned"):
        return ["N", "E", "D"]
    if dim == 3:
        return ["x", "y", "z"]
    if dim == 6 and "coupling" in name:
        return ["xy", "xz", "yx", "yz", "zx", "zy"]
    return [str(i) for i in range(dim)]


def shade_outages(ax, outages, tscale):
    for i, (a, b) in enumerate(outages):
        ax.axvspan(a / tscale, b / tscale, color="0.85", zorder=0,
                   label="GNSS outage" if i == 0 else None)


AID_COLORS = {"odometer": "tab:purple", "nonholonomic": "tab:olive", "zero_velocity": "tab:cyan",
              "zero_angular_rate": "tab:pink"}


def aid_spans(g, t_raw):
    """{aid: [(start, end), ...]} where each land-vehicle aid updated (events/counts:
    the updates in the interval up to each epoch, summed over trials); {} without them."""
    if "events" not in g or "counts" not in g["events"]:
        return {}
    d = g["events"]["counts"]
    counts = np.asarray(d[...], dtype=float).reshape(t_raw.size, -1)
    names = attr_list(d, "columns") or [f"event {i}" for i in range(counts.shape[1])]
    spans = {}
    for i, name in enumerate(names):
        active = counts[:, i] > 0
        if not active.any():
            continue
        # Epoch k counts the interval (t[k-1], t[k]]: shift the spans back one epoch.
        s = _low_satellite_spans(t_raw, active)
        step = float(np.median(np.diff(t_raw))) if t_raw.size > 1 else 0.0
        spans[name] = [(max(a - step, t_raw[0]), b - step) for a, b in s]
    return spans


def shade_aids(ax, spans, tscale):
    """A thin band per aid along the bottom of the axes where it was active."""
    for i, (name, ss) in enumerate(spans.items()):
        for j, (a, b) in enumerate(ss):
            ax.axvspan(a / tscale, b / tscale, ymin=0.03 * i, ymax=0.03 * (i + 1),
                       color=AID_COLORS.get(name, "0.5"), alpha=0.8, lw=0, zorder=0,
                       label=f"{name} updates" if j == 0 else None)


def plot_aiding(g, t_raw, outdir, title, written, prefix=""):
    """aiding.png: updates per second and trial of each land-vehicle aid."""
    d = g["events"]["counts"]
    counts = np.asarray(d[...], dtype=float).reshape(t_raw.size, -1)
    names = attr_list(d, "columns") or [f"event {i}" for i in range(counts.shape[1])]
    trials = max(int(np.asarray(d.attrs.get("trials", 1))), 1)
    t, tlabel, tscale = time_axis(t_raw)
    step = float(np.median(np.diff(t_raw))) if t_raw.size > 1 else 1.0
    fig, ax = plt.subplots(1, 1, figsize=(9, 3.6))
    outages = np.asarray(g["outages"][...], dtype=float).reshape(-1, 2) if "outages" in g else []
    shade_outages(ax, outages, tscale)
    for i, name in enumerate(names):
        ax.step(t, counts[:, i] / trials / step, where="pre", color=AID_COLORS.get(name, None), lw=1.2,
                label=name)
    ax.set_ylabel("accepted updates [1/s per trial]")
    ax.set_xlabel(tlabel)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8, ncol=3, framealpha=0.85)
    fig.suptitle(f"{title}: land-vehicle aiding ({trials} trials)")
    fig.tight_layout()
    save(fig, os.path.join(outdir, f"{prefix}aiding.png"), written)


def save(fig, path, written):
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    written.append(path)


# ---------------------------------------------------------------- runs

def plot_run(g, outdir, title, written, max_trials=5, prefix=""):
    t_raw = np.asarray(g["time"][...], dtype=float)
    t, tlabel, tscale = time_axis(t_raw)
    trials_in_stats = int(np.asarray(g.attrs.get("trials", 0)))
    outages = np.asarray(g["outages"][...], dtype=float).reshape(-1, 2) if "outages" in g else []
    aids = aid_spans(g, t_raw)

    for q in sorted(g["errors"].keys()):
        eg = g["errors"][q]
        if "rms" not in eg:
            continue
        rms = np.asarray(eg["rms"][...], dtype=float)
        if rms.ndim == 1:
            rms = rms[:, None]
        dim = rms.shape[1]
        sigma = np.asarray(eg["sigma"][...], dtype=float).reshape(rms.shape) if "sigma" in eg else None
        mean = np.asarray(eg["mean"][...], dtype=float).reshape(rms.shape) if "mean" in eg else None
        units = attr_str(eg, "units", "") or ""
        factor, unit = display_unit(units, q)
        labels = attr_list(eg, "axes") or default_axes(q, dim)
        trials = None
        if "trials" in g and q in g["trials"] and max_trials > 0:
            d = g["trials"][q]
            rows = np.arange(d.shape[0])
            if "status" in g["trials"]:  # draw trials that stayed in the statistics
                status = np.asarray(g["trials"]["status"][...]).reshape(-1)
                rows = rows[status[:rows.size] == 0]
            rows = rows[:max_trials]
            if rows.size > 0:
                trials = np.asarray(d[rows.tolist()], dtype=float).reshape(rows.size,
                                                                           rms.shape[0], dim)

        fig, axes = plt.subplots(dim, 1, sharex=True, figsize=(9, 2.1 * dim + 1.2), squeeze=False)
        for j in range(dim):
            ax = axes[j, 0]
            shade_outages(ax, outages, tscale)
            shade_aids(ax, aids, tscale)
            if sigma is not None:
                s = sigma[:, j] * factor
                ax.fill_between(t, -3 * s, 3 * s, color="tab:blue", alpha=0.12, lw=0,
                                label="filter ±3σ")
                ax.plot(t, s, color="tab:blue", lw=1.0, ls="--", label="filter ±1σ")
                ax.plot(t, -s, color="tab:blue", lw=1.0, ls="--")
            if trials is not None:
                for i in range(trials.shape[0]):
                    ax.plot(t, trials[i, :, j] * factor, color="0.4", lw=0.6, alpha=0.35,
                            label="trials" if i == 0 else None)
            if mean is not None:
                ax.plot(t, mean[:, j] * factor, color="tab:green", lw=0.9, label="ensemble mean")
            ax.plot(t, rms[:, j] * factor, color="tab:red", lw=1.6, label="ensemble RMS")
            ax.set_ylabel(f"{labels[j] if j < len(labels) else j} [{unit}]")
            ax.grid(True, alpha=0.3)
        axes[0, 0].legend(loc="upper left", fontsize=8, ncol=3, framealpha=0.85)
        axes[-1, 0].set_xlabel(tlabel)
        fig.suptitle(f"{title}: {q} error ({trials_in_stats} trials)")
        fig.tight_layout()
        save(fig, os.path.join(outdir, f"{prefix}{q}.png"), written)

    if "consistency" in g:
        c = g["consistency"]
        order = ["nees_position", "nees_velocity", "nees_attitude", "nees"]
        blocks = [b for b in order if b in c] + sorted(
            b for b in c.keys() if b.startswith("nees") and b not in order and b != "nees_time")
        if blocks:
            fig, axes = plt.subplots(len(blocks), 1, sharex=True,
                                     figsize=(9, 2.2 * len(blocks) + 1.2), squeeze=False)
            for i, b in enumerate(blocks):
                ax = axes[i, 0]
                plot_consistency(ax, t, np.asarray(c[b][...], dtype=float), c[b], b)
                shade_outages(ax, outages, tscale)
            axes[0, 0].legend(loc="upper right", fontsize=8, ncol=3, framealpha=0.85)
            axes[-1, 0].set_xlabel(tlabel)
            fig.suptitle(f"{title}: average NEES over {trials_in_stats} trials")
            fig.tight_layout()
            save(fig, os.path.join(outdir, f"{prefix}nees.png"), written)
        if "nis" in c and c["nis"].shape[0] > 0:
            nis = np.asarray(c["nis"][...], dtype=float)
            tn = np.asarray(c["nis_time"][...], dtype=float) / tscale if "nis_time" in c \
                else np.arange(nis.size)
            fig, ax = plt.subplots(1, 1, figsize=(9, 3.6))
            plot_consistency(ax, tn, nis, c["nis"], "average NIS", marker=True)
            shade_outages(ax, outages, tscale)
            ax.legend(loc="upper right", fontsize=8, ncol=3, framealpha=0.85)
            ax.set_xlabel(tlabel if "nis_time" in c else "update index")
            fig.suptitle(f"{title}: average NIS over {trials_in_stats} trials")
            fig.tight_layout()
            save(fig, os.path.join(outdir, f"{prefix}nis.png"), written)

    if "gnss" in g and isinstance(g["gnss"], h5py.Group):
        plot_gnss(g["gnss"], outdir, title, written, prefix)
    if "events" in g and "counts" in g["events"]:
        plot_aiding(g, t_raw, outdir, title, written, prefix)


def plot_consistency(ax, t, values, ds, label, marker=False):
    dof = attr_float(ds, "dof")
    lo, hi = attr_float(ds, "lower95"), attr_float(ds, "upper95")
    if np.isfinite(lo) and np.isfinite(hi):
        ax.axhspan(lo, hi, color="tab:green", alpha=0.18, lw=0, label="95% bounds")
    if np.isfinite(dof):
        ax.axhline(dof, color="tab:green", lw=1.0, ls="--", label=f"dof = {dof:g}")
    ax.plot(t, values, color="tab:red", lw=1.0 if not marker else 0.6,
            marker="." if marker else None, ms=3, label=label)
    finite = values[np.isfinite(values) & (values > 0)]
    if finite.size and np.isfinite(hi) and np.isfinite(lo) and lo > 0:
        top, bottom = max(finite.max(), hi), min(finite.min(), lo)
        if top / bottom > 30:
            ax.set_yscale("log")
    share = attr_float(ds, "inside_share")
    ax.set_ylabel(label if not np.isfinite(share) else f"{label}\n({100 * share:.0f}% inside)")
    ax.grid(True, alpha=0.3, which="both")


# ---------------------------------------------------------------- GNSS geometry

DOP_COLUMNS = ["GDOP", "PDOP", "HDOP", "VDOP", "TDOP"]
DOP_CLIP = 100.0  # a DOP above this is drawn at the top of the axis (marked), not to scale


def _low_satellite_spans(t, low):
    """[start, end] of each run of consecutive epochs flagged in `low`; an epoch lasts
    until the next one (the last one a median epoch interval)."""
    step = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    spans, k = [], 0
    while k < t.size:
        if not low[k]:
            k += 1
            continue
        j = k
        while j + 1 < t.size and low[j + 1]:
            j += 1
        end = t[j + 1] if j + 1 < t.size else t[j] + step
        spans.append((t[k], end))
        k = j + 1
    return spans


def plot_gnss(gg, outdir, title, written, prefix=""):
    """/gnss (computed on the truth): satellite count and DOPs over time, and a sky plot."""
    if "time" not in gg or gg["time"].shape[0] == 0:
        return
    t_raw = np.asarray(gg["time"][...], dtype=float).reshape(-1)
    m = t_raw.size
    t, tlabel, _ = time_axis(t_raw)
    sats = np.asarray(gg["satellites"][...], dtype=float).reshape(-1)[:m] \
        if "satellites" in gg else None
    dop, dop_names = None, []
    if "dop" in gg:
        dop = np.asarray(gg["dop"][...], dtype=float).reshape(m, -1)
        dop_names = [c.upper() for c in attr_list(gg["dop"], "columns")] or \
            DOP_COLUMNS[:dop.shape[1]]

    # 1. Visible satellites (step) and DOPs over time.
    if sats is not None or dop is not None:
        rows = (sats is not None) + (dop is not None)
        fig, axes = plt.subplots(rows, 1, sharex=True, figsize=(9, 2.6 * rows + 1.2),
                                 squeeze=False)
        axes = axes[:, 0]
        if sats is not None:
            low = np.isfinite(sats) & (sats < 4)
            for ax in axes:
                for i, (a, b) in enumerate(_low_satellite_spans(t, low)):
                    ax.axvspan(a, b, color="tab:orange", alpha=0.2, lw=0, zorder=0,
                               label="< 4 satellites" if i == 0 else None)
            ax = axes[0]
            ax.step(t, sats, where="post", color="tab:blue", lw=1.4, label="visible satellites")
            ax.axhline(4, color="0.3", lw=0.9, ls="--", label="4 (minimum for a fix)")
            finite = sats[np.isfinite(sats)]
            top = max(finite.max() if finite.size else 0.0, 4.0)
            ax.set_ylim(-0.5, top + 1.5)
            ax.yaxis.get_major_locator().set_params(integer=True)
            ax.set_ylabel("satellites")
            ax.grid(True, alpha=0.3)
            ax.legend(loc="lower left", fontsize=8, ncol=3, framealpha=0.85)
        if dop is not None:
            ax = axes[-1]
            colors = {"GDOP": "tab:red", "PDOP": "tab:purple", "HDOP": "tab:green",
                      "VDOP": "tab:blue"}
            shown = [(n, dop_names.index(n)) for n in ("GDOP", "PDOP", "HDOP", "VDOP")
                     if n in dop_names and dop_names.index(n) < dop.shape[1]]
            values = np.concatenate([dop[:, j] for _, j in shown]) if shown else np.array([])
            good = values[np.isfinite(values) & (values > 0)]
            clipped_any = False
            for n, j in shown:
                y = dop[:, j]
                over = np.isfinite(y) & (y > DOP_CLIP)
                ax.plot(t, np.where(over, DOP_CLIP, y), color=colors[n], lw=1.2, label=n)
                if over.any():
                    clipped_any = True
                    ax.plot(t[over], np.full(int(over.sum()), DOP_CLIP), ls="none", marker="^",
                            ms=5, color=colors[n])
            if good.size:
                lo, hi = good.min(), min(good.max(), DOP_CLIP)
                if hi / lo > 10:  # a spike: log axis keeps the nominal DOPs readable
                    ax.set_yscale("log")
                    ax.set_ylim(lo / 1.5, hi * 1.5)
                else:
                    ax.set_ylim(0, hi * 1.15)
            ax.set_ylabel(f"DOP\n(clipped at {DOP_CLIP:g}, ▲)" if clipped_any else "DOP")
            ax.grid(True, alpha=0.3, which="both")
            ax.legend(loc="upper left", fontsize=8, ncol=5, framealpha=0.85)
        axes[-1].set_xlabel(tlabel)
        fig.suptitle(f"{title}: GNSS visible satellites and dilution of precision")
        fig.tight_layout()
        save(fig, os.path.join(outdir, f"{prefix}gnss_dop.png"), written)

    # 2. Sky plot: north up, azimuth clockwise, radius 90 - elevation [deg].
    if "azimuth" not in gg or "elevation" not in gg:
        return
    az = np.asarray(gg["azimuth"][...], dtype=float).reshape(m, -1)
    el = np.asarray(gg["elevation"][...], dtype=float).reshape(m, -1)
    n_sat = az.shape[1]
    ids = np.asarray(gg["satellite_ids"][...]).reshape(-1) if "satellite_ids" in gg \
        else np.arange(1, n_sat + 1)
    fig = plt.figure(figsize=(7.5, 7.5))
    ax = fig.add_subplot(1, 1, 1, projection="polar")
    ax.set_theta_zero_location("N")
    ax.set_theta_direction(-1)
    cmap = plt.get_cmap("tab20")  # the ten dark colours first, then the light ones
    drawn = 0
    for s in range(n_sat):
        vis = np.isfinite(az[:, s]) & np.isfinite(el[:, s])
        if not vis.any():
            continue
        theta = np.where(vis, az[:, s], np.nan)
        r = np.where(vis, np.clip(90.0 - el[:, s] / DEG, 0.0, 90.0), np.nan)
        col = cmap((2 * drawn) % 20 + (drawn // 10) % 2)
        ax.plot(theta, r, color=col, lw=1.6)
        k = np.flatnonzero(vis)
        ax.plot(theta[k[0]], r[k[0]], ls="none", marker="o", ms=3, color=col, mfc="white")
        ax.plot(theta[k[-1]], r[k[-1]], ls="none", marker="o", ms=6, color=col)
        label = str(int(ids[s])) if s < ids.size else str(s)
        ax.annotate(label, (theta[k[-1]], r[k[-1]]), xytext=(4, 4),
                    textcoords="offset points", fontsize=9, color=col, fontweight="bold")
        drawn += 1
    ax.set_rlim(0, 90)
    ax.set_rticks([0, 30, 60, 90])
    ax.set_yticklabels(["90°", "60°", "30°", "0°"], fontsize=8)
    ax.set_rlabel_position(157.5)
    ax.set_xticks(np.arange(0, 2 * math.pi, math.pi / 4))
    ax.set_xticklabels(["N", "NE", "E", "SE", "S", "SW", "W", "NW"])
    ax.grid(True, alpha=0.4)
    ax.set_title(f"{title}: GNSS sky plot\n{drawn} of {n_sat} satellites seen "
                 f"(track from ○ to ●, labelled by id; radius: elevation)", fontsize=10)
    fig.tight_layout()
    save(fig, os.path.join(outdir, f"{prefix}gnss_sky.png"), written)


# ---------------------------------------------------------------- Allan

def plot_allan(f, outdir, title, written):
    tau = np.asarray(f["tau"][...], dtype=float)
    for sensor in ("gyro", "accel"):
        if sensor not in f or "adev" not in f[sensor]:
            continue
        sg = f[sensor]
        adev = np.asarray(sg["adev"][...], dtype=float).reshape(tau.size, -1)
        theory = np.asarray(sg["theory"][...], dtype=float).reshape(tau.size, -1) \
            if "theory" in sg else None
        # navmc allan --fit: the fitted model and the data's confidence interval
        fit = np.asarray(sg["fit"][...], dtype=float).reshape(tau.size, -1) \
            if "fit" in sg else None
        lower = np.asarray(sg["lower"][...], dtype=float).reshape(tau.size, -1) \
            if "lower" in sg and "upper" in sg else None
        upper = np.asarray(sg["upper"][...], dtype=float).reshape(tau.size, -1) \
            if lower is not None else None
        confidence = float(f.attrs["confidence"]) if "confidence" in f.attrs else None
        units = attr_str(sg["adev"], "units") or attr_str(sg, "units") or \
            ("rad/s" if sensor == "gyro" else "m/s^2")
        if units == "rad/s":
            factor, unit = 3600.0 / DEG, "deg/h"
        elif units == "m/s^2":
            factor, unit = 1.0 / (1e-6 * G0), "µg"
        else:
            factor, unit = 1.0, units
        fig, ax = plt.subplots(1, 1, figsize=(7.5, 5.5))
        colors = ["tab:red", "tab:green", "tab:blue"]
        for j in range(adev.shape[1]):
            col = colors[j % 3]
            name = "xyz"[j] if j < 3 else str(j)
            if fit is None:
                ax.loglog(tau, adev[:, j] * factor, color=col, lw=1.4, marker="o", ms=3,
                          label=f"{name} simulated")
            elif lower is not None:
                y = adev[:, j] * factor
                yerr = np.vstack([y - lower[:, j] * factor, upper[:, j] * factor - y])
                level = f" ({100 * confidence:.0f}% interval)" if confidence else ""
                ax.errorbar(tau, y, yerr=yerr, color=col, ls="none", marker="o", ms=3,
                            elinewidth=0.8, capsize=2, label=f"{name} log{level}")
            else:
                ax.loglog(tau, adev[:, j] * factor, color=col, ls="none", marker="o", ms=3,
                          label=f"{name} log")
            if theory is not None:
                ax.loglog(tau, theory[:, j] * factor, color=col, lw=1.2, ls="--",
                          label=f"{name} theory")
            if fit is not None:
                ax.loglog(tau, fit[:, j] * factor, color=col, lw=1.3, label=f"{name} fit")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("averaging time τ [s]")
        ax.set_ylabel(f"Allan deviation [{unit}]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, ncol=2)
        heading = f"{title}: {sensor} Allan deviation"
        if fit is not None:
            T = float(sg.attrs["correlation_time"]) if "correlation_time" in sg.attrs else 0.0
            heading += f", fitted model (T = {T:.3g} s)" if T > 0 else ", fitted model"
        ax.set_title(heading)
        fig.tight_layout()
        save(fig, os.path.join(outdir, f"allan_{sensor}.png"), written)


# ---------------------------------------------------------------- sweeps

def read_table(f):
    """The sweep table as an ordered dict name -> numpy array, and the varied names."""
    t = f["sweep"]["table"]
    cols = {}
    if isinstance(t, h5py.Group):
        for name in t.keys():
            cols[name] = t[name][...]
    else:
        data = t[...]
        for name in data.dtype.names:
            cols[name] = data[name]
    for name, v in list(cols.items()):
        if v.dtype.kind in ("S", "O"):
            cols[name] = np.array([x.decode() if isinstance(x, bytes) else str(x) for x in v])
    varied = attr_list(t, "varied") or attr_list(f["sweep"], "varied")
    if not varied:
        strings = [n for n, v in cols.items() if v.dtype.kind in ("U", "S", "O")]
        varied = strings[:1] or list(cols.keys())[:1]
    return t, cols, varied


def metric_unit(t, name):
    if isinstance(t, h5py.Group) and name in t:
        u = attr_str(t[name], "units")
        if u:
            return u
    n = name.lower()
    if "share" in n or "nis" in n or "nees" in n:
        return "1"
    if "per_second" in n:
        return "1/s"
    if "run_time" in n or n.endswith("_s"):
        return "s"
    if any(k in n for k in ("rms", "cep", "horizontal", "vertical", "error", "_m")):
        return "m"
    return ""


def is_numeric(v):
    return v.dtype.kind in ("i", "u", "f")


def plot_sweep(f, outdir, title, written):
    t, cols, varied = read_table(f)
    varied = [v for v in varied if v in cols]
    if not varied:
        raise SystemExit("navmc plot: /sweep/table has no varied column")
    x_name = varied[0]
    series_name = varied[1] if len(varied) > 1 else None
    skip = set(varied) | {"point", "index", "id"}
    metrics = [n for n, v in cols.items() if n not in skip and is_numeric(v) and v.ndim == 1]
    x = cols[x_name]
    categorical = not is_numeric(x)
    if categorical:
        cats = list(dict.fromkeys(x.tolist()))
        xpos = np.array([cats.index(v) for v in x.tolist()], dtype=float)
    else:
        xpos = x.astype(float)
    series = [None] if series_name is None else list(dict.fromkeys(cols[series_name].tolist()))
    for metric in metrics:
        y = cols[metric].astype(float)
        fig, ax = plt.subplots(1, 1, figsize=(8, 5))
        for s in series:
            sel = np.ones(x.shape, bool) if s is None else (cols[series_name] == s)
            order = np.argsort(xpos[sel], kind="stable")
            label = None if s is None else f"{series_name} = {s}"
            ax.plot(xpos[sel][order], y[sel][order], marker="o", ms=4, lw=1.3, label=label)
        if categorical:
            ax.set_xticks(range(len(cats)))
            ax.set_xticklabels(cats, rotation=20 if len(cats) > 4 else 0, ha="right"
                               if len(cats) > 4 else "center")
        else:
            pos = xpos[np.isfinite(xpos)]
            if pos.size and pos.min() > 0 and pos.max() / pos.min() >= 100:
                ax.set_xscale("log")
        xu = metric_unit(t, x_name)
        ax.set_xlabel(f"{x_name} [{xu}]" if xu else x_name)
        yu = metric_unit(t, metric)
        ax.set_ylabel(f"{metric} [{yu}]" if yu else metric)
        yp = y[np.isfinite(y)]
        if yp.size and yp.min() > 0 and yp.max() / yp.min() >= 100:
            ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        if series_name is not None:
            ax.legend(fontsize=8)
        ax.set_title(f"{title}: {metric} vs {x_name}")
        fig.tight_layout()
        save(fig, os.path.join(outdir, f"sweep_{metric}.png"), written)



# ---------------------------------------------------------------- budgets

def _budget_parts(bg, sources, comps):
    """Per source, the variance summed over the components `comps` (K)."""
    return [np.sum(np.asarray(bg[src][...], dtype=float)[:, comps], axis=1) for src in sources]


def _top_sources(parts, sources, k, n=7):
    """Indices of the n largest contributions at epoch k, the rest lumped."""
    order = sorted(range(len(sources)), key=lambda i: -parts[i][k])
    return order[:n], order[n:]


def budget_ylim(curves, fall=0.1, margin=1.2):
    """Upper y-limit of a budget panel that keeps the whole run readable: the
    initial transient (the epochs before the largest curve first falls to
    `fall` of its first value: the prior heading variance until the motion
    makes heading observable) is left out of the scale; an outage's growth
    later in the run is not. Returns (top, peak): top is `margin` times the
    largest value after the transient, peak the clipped maximum of the
    transient (None when nothing is clipped)."""
    upper = np.max(np.vstack([np.asarray(c, dtype=float) for c in curves]), axis=0)
    upper = np.where(np.isfinite(upper), upper, 0.0)
    if upper.size == 0 or upper.max() <= 0:
        return None, None
    fell = np.nonzero(upper <= fall * upper[0])[0] if upper[0] > 0 else np.array([], dtype=int)
    if fell.size == 0 or upper[fell[0]:].max() <= 0:
        return margin * float(upper.max()), None
    top = margin * float(upper[fell[0]:].max())
    peak = float(upper[:fell[0]].max())
    return top, (peak if peak > top else None)


def plot_budget(f, outdir, title, written):
    t_raw = np.asarray(f["time"][...], dtype=float)
    t, tlabel, tscale = time_axis(t_raw)
    outages = np.asarray(f["outages"][...], dtype=float).reshape(-1, 2) if "outages" in f else []
    panels = [("position_ned", [0, 1], "horizontal position"), ("position_ned", [2], "vertical position"),
              ("attitude_ned", [2], "heading"), ("attitude_ned", [0, 1], "tilt")]
    panels = [p for p in panels if p[0] in f["budget"]]
    if not panels:
        return
    # 1. Stacked variance over time, each panel's sources sorted by their final share.
    fig, axes = plt.subplots(len(panels), 1, figsize=(10, 3.2 * len(panels)), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, (q, comps, label) in zip(axes, panels):
        bg = f["budget"][q]
        sources = attr_list(bg, "sources")
        units = attr_str(f["covariance"][q], "units", "")
        scale, unit = display_unit(units, q)
        parts = _budget_parts(bg, sources, comps)
        top, rest = _top_sources(parts, sources, len(t) - 1)
        stack = [parts[i] * scale * scale for i in top]
        labels = [sources[i] for i in top]
        if rest:
            stack.append(np.sum([parts[i] for i in rest], axis=0) * scale * scale)
            labels.append(f"{len(rest)} others")
        ax.stackplot(t, *stack, labels=labels, alpha=0.85)
        filt = np.sum(np.asarray(f["covariance"][q]["filter"][...], dtype=float)[:, comps] ** 2, axis=1)
        ax.plot(t, filt * scale * scale, "k--", lw=1.2, label="filter's own variance")
        top, peak = budget_ylim([np.sum(stack, axis=0), filt * scale * scale])
        if top is not None:
            ax.set_ylim(0.0, top)
        if peak is not None:
            ax.text(0.99, 0.97, f"clipped: peak {peak:.3g} {unit}$^2$", transform=ax.transAxes,
                    ha="right", va="top", fontsize=7)
        shade_outages(ax, outages, tscale)
        ax.set_ylabel(f"{label} variance [{unit}$^2$]")
        ax.legend(fontsize=7, loc="upper left", ncol=2)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(tlabel)
    fig.suptitle(f"{title}: error budget (true variance by source)")
    fig.tight_layout()
    save(fig, os.path.join(outdir, "budget_time.png"), written)

    # 2. Bars at the final epoch and at the worst epoch of the outages (else the worst epoch).
    q, comps = "position_ned", [0, 1]
    if q not in f["budget"]:
        return
    bg = f["budget"][q]
    sources = attr_list(bg, "sources")
    parts = _budget_parts(bg, sources, comps)
    total = np.sum(parts, axis=0)
    inside = np.zeros(len(t_raw), dtype=bool)
    for a, b in outages:
        inside |= (t_raw >= a) & (t_raw <= b + 1e-9)
    worst = int(np.argmax(np.where(inside, total, -1.0))) if inside.any() else int(np.argmax(total))
    epochs = [(len(t_raw) - 1, f"final, t = {t_raw[-1]:.0f} s"),
              (worst, f"worst {'outage ' if inside.any() else ''}epoch, t = {t_raw[worst]:.0f} s")]
    fig, axes = plt.subplots(1, 2, figsize=(12, 0.35 * len(sources) + 2), sharey=True)
    order = sorted(range(len(sources)), key=lambda i: -parts[i][worst])
    y = np.arange(len(sources))
    for ax, (k, label) in zip(axes, epochs):
        share = np.array([100.0 * parts[i][k] / total[k] if total[k] > 0 else 0.0 for i in order])
        ax.barh(y, share, color="tab:blue")
        ax.set_yticks(y)
        ax.set_yticklabels([sources[i] for i in order], fontsize=8)
        ax.invert_yaxis()
        ax.set_xlabel("share of the true horizontal variance [%]")
        ax.set_title(f"{label}: 1-sigma {math.sqrt(total[k]):.3g} m", fontsize=9)
        ax.grid(axis="x", alpha=0.3)
    fig.suptitle(f"{title}: horizontal position budget")
    fig.tight_layout()
    save(fig, os.path.join(outdir, "budget_bars.png"), written)

# ---------------------------------------------------------------- main

def detect(f):
    if "sweep" in f and isinstance(f["sweep"], h5py.Group) and "table" in f["sweep"]:
        return "sweep"
    if "tau" in f and ("gyro" in f or "accel" in f):
        return "allan"
    if "errors" in f:
        return "run"
    if "covariance" in f and "budget" in f:
        return "budget"
    return None


def main(argv=None):
    p = argparse.ArgumentParser(description="Plot a navmc result file (run, Allan, sweep or budget).")
    p.add_argument("result", help="result file (.h5)")
    p.add_argument("-o", "--output", help="output directory (default: RESULT_plots)")
    p.add_argument("--trials", type=int, default=5, help="individual trials drawn (default 5)")
    p.add_argument("--points", action="store_true",
                   help="for a sweep, also plot every /points/NNN run into DIR/points/NNN")
    a = p.parse_args(argv)

    if not os.path.exists(a.result):
        print(f"navmc plot: no such file: {a.result}", file=sys.stderr)
        return 2
    outdir = a.output or os.path.splitext(a.result)[0] + "_plots"
    os.makedirs(outdir, exist_ok=True)
    stem = os.path.splitext(os.path.basename(a.result))[0]
    written = []
    with h5py.File(a.result, "r") as f:
        kind = detect(f)
        title = scenario_name(f, stem)
        if kind == "run":
            plot_run(f, outdir, title, written, max_trials=a.trials)
        elif kind == "allan":
            plot_allan(f, outdir, title, written)
        elif kind == "budget":
            plot_budget(f, outdir, title, written)
        elif kind == "sweep":
            plot_sweep(f, outdir, title, written)
            if a.points and "points" in f:
                for name in sorted(f["points"].keys()):
                    g = f["points"][name]
                    if "errors" not in g:
                        continue
                    sub = os.path.join(outdir, "points", name)
                    os.makedirs(sub, exist_ok=True)
                    plot_run(g, sub, f"{scenario_name(g, title)} [{name}]", written,
                             max_trials=a.trials)
        else:
            print(f"navmc plot: {a.result} is not a navmc run, Allan, sweep or budget file",
                  file=sys.stderr)
            return 2
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
