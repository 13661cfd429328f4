#!/usr/bin/env python3
"""Build reports/out/report.html (self-contained, PNGs embedded as base64)
from the CSVs sand-validate writes. It only reads; the C driver computes."""
import base64, csv, html, io, os, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandio  # noqa: E402  (the outputs' reader, beside this script)


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


def png(fig, outdir, name):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    fig.savefig(os.path.join(outdir, name + ".png"), dpi=110, bbox_inches="tight")
    plt.close(fig)
    return '<img alt="%s" src="data:image/png;base64,%s">' % (name, base64.b64encode(buf.getvalue()).decode())


def fig_vcrit(res, data, outdir):
    rows = read(os.path.join(res, "vcrit_size.csv"))
    r = [num(x["radius_um"]) for x in rows]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.loglog(r, [num(x["vcrit_jkr_m_s"]) for x in rows], "s-", ms=3, label="energy balance: JKR only")
    ax.loglog(r, [num(x["vcrit_calibrated_m_s"]) for x in rows], "D-", ms=3, label="energy balance: calibrated asperities")
    ax.fill_between(r, [num(x["vcrit_minus_m_s"]) for x in rows], [num(x["vcrit_plus_m_s"]) for x in rows],
                    alpha=0.25, label="calibration 1 sigma")
    pts = [l for l in open(data) if l.strip() and not l.startswith("#")][1:]
    for l in pts:
        f = l.split(",")
        ax.errorbar(float(f[0]), float(f[1]), yerr=float(f[2]), fmt="^k", capsize=3)
    ax.plot([], [], "^k", label="Poppe et al. 2000")
    # The reference solver's and the simulator's values at the radii the
    # validation cases run (grain on a flat), over the energy-balance lines.
    cases = read(os.path.join(res, "validation.csv"))
    for col, mk, lab in [("reference", "o", "CVODE reference"), ("simulated", "x", "simulator")]:
        xs, ys = [], []
        for c in cases:
            for prefix in ("vcrit-jkr-", "calib-vcrit-"):
                if c["id"].startswith(prefix) and c["id"].endswith("um-flat" if prefix == "vcrit-jkr-" else "um"):
                    rad = c["id"][len(prefix):].split("um")[0]
                    if num(c[col]) == num(c[col]):
                        xs.append(float(rad))
                        ys.append(num(c[col]))
        ax.plot(xs, ys, mk, ms=8, mfc="none", label=lab)
    ax.set_xlabel("grain radius [um] (on a flat silica target)")
    ax.set_ylabel("critical sticking velocity [m/s]")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    return png(fig, outdir, "vcrit_size")


def fig_vibration(res, outdir):
    """PD08 fig. 2: top, the total over 100 periods; bottom, the exchange
    between kinetic and potential energy over the first three periods.
    Energies in units of the initial vibration energy."""
    rows = read(os.path.join(res, "vibration.csv"))
    fig, axs = plt.subplots(2, 2, figsize=(11, 6.5), sharey="row")
    styles = {"reference": ("-", 1.6), "simulator": (":", 1.4)}
    for col, d in enumerate(["undamped", "damped"]):
        for model, (ls, lw) in styles.items():
            sel = [x for x in rows if x["damping"] == d and x["model"] == model]
            if not sel:
                continue
            t = np.array([num(x["t_periods"]) for x in sel])
            e0 = num(sel[0]["E_tot_erg"])
            tot = np.array([num(x["E_tot_erg"]) for x in sel]) / e0
            axs[0, col].plot(t, tot, ls, lw=lw, label="%s total" % model)
            zoom = t <= 3.0
            for key, lab in [("E_kin_erg", "kinetic"), ("E_pot_erg", "potential")]:
                y = np.array([num(x[key]) for x in sel]) / e0
                axs[1, col].plot(t[zoom], y[zoom], ls, lw=lw, label="%s %s" % (model, lab))
            axs[1, col].plot(t[zoom], tot[zoom], ls, lw=lw, color="k", alpha=0.5)
        axs[0, col].set_title("undamped (a)" if d == "undamped" else "damped: 95 % in 100 periods (b)")
        axs[0, col].set_xlabel("time [small-amplitude periods]")
        axs[1, col].set_xlabel("time [small-amplitude periods] (first three)")
        for ax in axs[:, col]:
            ax.grid(True, alpha=0.3)
    axs[0, 1].axhline(0.05, color="gray", lw=0.8, ls="--", label="5 % left")
    axs[0, 0].set_ylabel("total energy / initial")
    axs[1, 0].set_ylabel("energy / initial")
    axs[0, 1].legend(fontsize=7)
    axs[1, 1].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return png(fig, outdir, "vibration")


def fig_restitution(res, outdir):
    rows = read(os.path.join(res, "restitution.csv"))
    x = [num(r["v_m_s"]) for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogx(x, [num(r["e_analytic"]) for r in rows], "-", label="sqrt(1 - v_c^2/v^2)")
    ax.semilogx(x, [num(r["e_reference"]) for r in rows], "o", mfc="none", label="reference (CVODE)")
    ax.semilogx(x, [num(r["e_simulated"]) for r in rows], "x", label="simulator")
    ax.set_xlabel("impact speed [m/s] (0.6 um silica on a flat, pure JKR)")
    ax.set_ylabel("coefficient of restitution")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    return png(fig, outdir, "restitution")


def fig_chain(res, outdir):
    rows = read(os.path.join(res, "chain_pulse.csv"))
    t = sorted(set(num(r["t_s"]) for r in rows))
    g = sorted(set(int(r["grain"]) for r in rows))
    z = np.full((len(t), len(g)), np.nan)
    ti = {v: i for i, v in enumerate(t)}
    for r in rows:
        z[ti[num(r["t_s"])], int(r["grain"])] = num(r["displacement_delta0"])
    fig, ax = plt.subplots(figsize=(6, 4))
    im = ax.imshow(z, aspect="auto", origin="lower", cmap="RdBu_r",
                   extent=[g[0] - 0.5, g[-1] + 0.5, t[0] * 1e9, t[-1] * 1e9], vmin=-0.5, vmax=0.5)
    fig.colorbar(im, label="displacement [delta0]")
    ax.set_xlabel("grain")
    ax.set_ylabel("time [ns]")
    ax.set_title("pulse along a chain of 50 x 0.6 um silica grains")
    return png(fig, outdir, "chain_pulse")


# The studies of workprecision.csv in two rows: the normal force (against
# the reference solver) and the tangential channels (against closed forms;
# the aggregate's error is its energy offset). A study not listed here
# still gets a panel, in a third row.
WP_ROWS = [["vcrit", "restitution", "energy_decay", "chain_sound_speed"],
           ["roll_over", "slide_slip", "twist_slip", "aggregate_energy"]]
WP_TITLES = {"vcrit": "v_crit (0.6 um on a flat)", "restitution": "restitution at 2 v_crit",
             "energy_decay": "damped vibration: energy left", "chain_sound_speed": "chain50 front speed",
             "roll_over": "rolling: quarter roll-over loss", "slide_slip": "sliding: one slip's loss",
             "twist_slip": "twisting: one slip's loss",
             "aggregate_energy": "100-grain PCA, all channels, 1e5 default steps:\nmax |E - E0| / E_kin"}


def fig_workprecision(res, outdir):
    rows = read(os.path.join(res, "workprecision.csv"))
    present = set(r["study"] for r in rows)
    grid = [[s for s in line if s in present] for line in WP_ROWS]
    extra = sorted(present - set(s for line in WP_ROWS for s in line))
    grid = [line for line in grid + [extra] if line]
    ncol = max(len(line) for line in grid)
    fig, axs = plt.subplots(len(grid), ncol, figsize=(3.6 * ncol, 3.2 * len(grid)), squeeze=False)
    for i, line in enumerate(grid):
        for j in range(ncol):
            ax = axs[i][j]
            if j >= len(line):
                ax.set_visible(False)
                continue
            st = line[j]
            orders = []
            for integ, m in [("verlet", "o-"), ("euler", "s--")]:
                sel = [r for r in rows if r["study"] == st and r["integrator"] == integ and num(r["rel_error"]) > 0]
                ax.loglog([num(r["steps_per_period"]) for r in sel], [num(r["rel_error"]) for r in sel], m, ms=4,
                          label=integ)
                o = [num(r["observed_order"]) for r in sel if num(r["observed_order"]) == num(r["observed_order"])]
                orders.append("%s %.2g" % (integ, o[-1]) if o else "")
            ax.axvline(50, color="gray", lw=0.8, ls=":", label="default (50)")
            ax.set_title("%s\norder (finest): %s" % (WP_TITLES.get(st, st), ", ".join(x for x in orders if x)),
                         fontsize=8.5)
            ax.set_xlabel("steps per period of the fastest mode", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.grid(True, which="both", alpha=0.3)
        axs[i][0].set_ylabel("relative error" if i == 0 else "relative error (energy: offset)", fontsize=8)
    axs[0][0].legend(fontsize=8)
    fig.tight_layout()
    return png(fig, outdir, "workprecision")



def lab_fit(data_dir, kind="unidirectional"):
    """The laboratory's Fermi-type fit phi(p) (validation/data/compression_lab.csv)."""
    t = sandio.read_csv(os.path.join(data_dir, "compression_lab.csv"))
    k = list(t["kind"]).index(kind)
    f1, f2, d, pm, err = (float(t[c][k]) for c in ("phi1", "phi2", "Delta", "p_m_Pa", "phi1_err"))
    status = t["status"][k]
    return (lambda p: f2 - (f2 - f1) / (np.exp((np.log10(p) - np.log10(pm)) / d) + 1)), err, status


def blocks(c, cols, size=100):
    """The on-curve windows of compression.csv in blocks of `size`
    consecutive windows, each column's median per block (as
    validation/val_compress.c reads the curve)."""
    on = c["on_curve"] > 0
    n = on.sum() // size
    return [np.median(c[k][on][:n * size].reshape(n, size), axis=1) for k in cols]


def binned(p, y, dex=0.1, least=3):
    """Median of y in bins of `dex` in lg p (bins with at least `least` points)."""
    lp = np.log10(np.clip(p, 1e-30, None))
    edges = np.arange(np.floor(lp.min() / dex) * dex, lp.max() + dex, dex)
    x, m = [], []
    for a in edges[:-1]:
        sel = (lp >= a) & (lp < a + dex)
        if sel.sum() >= least:
            x.append(10 ** (a + dex / 2))
            m.append(np.median(y[sel]))
    return np.array(x), np.array(m)


def fig_compression(res, data_dir, outdir):
    """PD08 fig. "compression": phi(P) of the paper-size cake against the
    laboratory curve and the paper's statements."""
    c = sandio.read_csv(os.path.join(res, "cake-compress", "compression.csv"))
    on = (c["on_curve"] > 0) & (c["pressure_Pa"] > 0)
    lab, lab_err, status = lab_fit(data_dir)
    fig, ax = plt.subplots(figsize=(6.5, 4.6))
    ax.semilogx(c["pressure_Pa"][on][::25], c["filling_factor"][on][::25], ".", ms=1, alpha=0.15, color="gray",
                label="sand, 10-step windows (1 in 25)")
    P, phi, err = blocks(c, ["pressure_Pa", "filling_factor", "filling_factor_err"])
    keep = P > 0
    ax.semilogx(P[keep], phi[keep], ".", ms=2, alpha=0.5, color="C0", label="sand, blocks of 100 windows")
    x, m = binned(P[keep], phi[keep])
    _, e = binned(P[keep], err[keep])
    ax.errorbar(x, m, yerr=e, fmt="s", ms=4, color="C0", capsize=2,
                label="sand, median per 0.1 dex; error: 6 vs 5.4 um cylinder")
    p = np.logspace(1, 5, 200)
    ax.plot(p, lab(p), "k-", label="laboratory fit, Blum & Schraepler 2004 (%s)" % status)
    ax.fill_between(p, lab(p) - lab_err, lab(p) + lab_err, color="k", alpha=0.15,
                    label="its cake's phi0 +- %.2g" % lab_err)
    ax.axvline(500, color="gray", ls=":", label="PD08: onset about 500 Pa")
    ax.axhline(0.35, color="gray", ls="--", label="PD08: maximum about 0.35")
    ax.set_xlabel("pressure [Pa] (highest force in each 10-step window / initial cross-section)")
    ax.set_ylabel("filling factor (inner 6 um cylinder)")
    ax.set_xlim(10, 1e5)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title("paper-size PCA cake between 100 um wall grains, 0.05 m/s", fontsize=9)
    return png(fig, outdir, "compression")


def fig_cross_section(res, outdir):
    """PD08 fig. "cakecrosssection": A/A0 against the pressure."""
    c = sandio.read_csv(os.path.join(res, "cake-compress", "compression.csv"))
    P, a, ae = blocks(c, ["pressure_Pa", "area_ratio", "area_ratio_err"])
    keep = P > 0
    x, m = binned(P[keep], a[keep])
    _, e = binned(P[keep], ae[keep])
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.errorbar(x, m, yerr=e, fmt="o", ms=4, capsize=2, label="sand: convex hull of the grains in contact + r")
    ax.plot([1e4], [4], "v", color="C3", ms=8, label="PD08: almost 4 (40 % uncertainty)")
    ax.axhline(1.6, color="k", ls="--", label="laboratory 2 cm cake: x1.6 at the end")
    ax.set_xscale("log")
    ax.set_xlabel("pressure [Pa]")
    ax.set_ylabel("cross-section / initial")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return png(fig, outdir, "cross_section")


def fig_profile(res, outdir):
    """phi across the paper-size cake: in cylinders on its axis spanning the
    gap, of growing radius (results/compression_profile.csv, from the run's
    frames): whether PD08's 6 um cylinder measures the cake or its core."""
    t = sandio.read_csv(os.path.join(res, "compression_profile.csv"))
    fig, ax = plt.subplots(figsize=(7.5, 4))
    for k, p in enumerate(sorted(set(t["pressure_Pa"]))):
        sel = t["pressure_Pa"] == p
        r, phi = t["radius_um"][sel], t["phi"][sel]
        order = np.argsort(r)
        lab = "first frame" if p == 0 else "%g kPa" % (p / 1e3)
        ax.plot(r[order], phi[order], "o-", ms=4, color="C%d" % k, label=lab)
    r6 = t["radius_um"][list(t["cylinder"]).index("inner")]
    ax.axvline(r6, color="gray", ls=":", label="PD08's inner cylinder (%g um)" % r6)
    ax.set_xlabel("radius of the cylinder on the cake's axis [um] (the cut's: %.3g)" % t["radius_um"].max())
    ax.set_ylabel("filling factor inside it")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    ax.set_title("paper-size PCA cake: phi inside a cylinder of growing radius", fontsize=9)
    fig.tight_layout()
    return png(fig, outdir, "compression_profile")


def fig_cake_frames(res, outdir):
    """PD08 fig. "setup": the cake seen from the side at t = 0 and when the
    pressure (0.1 dex median) first reaches 0.2, 2, 5 and 10 kPa."""
    d = os.path.join(res, "cake-compress")
    c = sandio.read_csv(os.path.join(d, "compression.csv"))
    frames = sandio.read_xyz(os.path.join(d, "frames.xyz"))
    times = np.array([f.info["Time"] for f in frames])
    # the blocks' pressure, as the curve reads it; the first block at a pressure
    tm, Pm = blocks(c, ["time_s", "pressure_Pa"])
    want = [(0, "initial")] + [(p, "%g kPa" % (p / 1e3)) for p in (200, 2e3, 5e3, 1e4)]
    fig, axs = plt.subplots(1, len(want), figsize=(3 * len(want), 3.6), sharey=True)
    z0 = frames[0]["pos"][:, 2]
    for ax, (p, label) in zip(axs, want):
        if p == 0:
            k = 0
        else:
            hit = np.nonzero(Pm >= p)[0]
            if not len(hit):
                ax.set_title("%s: not reached" % label, fontsize=9)
                ax.axis("off")
                continue
            k = int(np.argmin(abs(times - tm[hit[0]])))
        f = frames[k]
        x, z, r = f["pos"][:, 0] * 1e4, f["pos"][:, 2] * 1e4, f["radius"] * 1e4
        ax.add_collection(PatchCollection([Circle((a, b), q) for a, b, q in zip(x, z, r)],
                                          facecolor="C0", edgecolor="k", lw=0.2, alpha=0.6))
        ax.set_aspect("equal")
        ax.set_xlim(x.mean() - 14, x.mean() + 14)
        ax.set_ylim(z0.min() * 1e4 - 2, z0.max() * 1e4 + 2)
        ax.set_title("%s (t = %.3g s)" % (label, f.info["Time"]), fontsize=9)
        ax.set_xlabel("x [um]")
    axs[0].set_ylabel("z [um] (wall moving down)")
    fig.tight_layout()
    return png(fig, outdir, "cake_frames")


def fig_compression_studies(res, data_dir, outdir):
    """make studies: the seeds' mean +- sd (wall grains, planes), RBD cakes
    of growing size, and the wall speed and model variants, against the
    laboratory curve."""
    t = sandio.read_csv(os.path.join(res, "studies", "compression_curves.csv"))
    lab, lab_err, status = lab_fit(data_dir)
    p = np.logspace(1, 5, 200)
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.6), sharey=True)
    for ax in axs:
        ax.plot(p, lab(p), "k-", label="laboratory fit (%s)" % status)
        ax.fill_between(p, lab(p) - lab_err, lab(p) + lab_err, color="k", alpha=0.15)
        ax.set_xscale("log")
        ax.set_xlim(10, 1e5)
        ax.grid(True, which="both", alpha=0.3)
        ax.set_xlabel("pressure [Pa]")
    axs[0].set_ylabel("filling factor (inner cylinder; periodic: the slab)")
    study, variant = np.array(t["study"]), np.array(t["variant"])
    P, phi = t["pressure_Pa"], t["filling_factor"]

    def band(ax, sel, label, color, style="-"):
        seeds = sorted(set(t["seed"][sel]))
        grid = sorted(set(np.round(np.log10(P[sel]), 2)))
        m, sd, x = [], [], []
        for g in grid:
            v = phi[sel & (np.round(np.log10(P), 2) == g)]
            if len(v) >= (1 if len(seeds) == 1 else max(2, len(seeds) - 1)):
                x.append(10 ** g)
                m.append(v.mean())
                sd.append(v.std(ddof=1) if len(v) > 1 else 0.0)
        x, m, sd = map(np.array, (x, m, sd))
        ax.plot(x, m, style, color=color, label="%s (%d seed%s)" % (label, len(seeds), "s" * (len(seeds) > 1)))
        if len(seeds) > 1:
            ax.fill_between(x, m - sd, m + sd, color=color, alpha=0.2)

    for name, lab_, col in [("study-compress-seeds", "PCA cake, 100 um wall grains", "C0"),
                            ("study-compress-plane", "PCA cake, planes", "C1")]:
        sel = study == name
        if sel.any():
            band(axs[0], sel, lab_, col)
    sel = study == "study-compress-rbd-size"
    runs = sandio.read_csv(os.path.join(res, "studies", "compression_runs.csv"))
    rs, rv = np.array(runs["study"]) == "study-compress-rbd-size", np.array(runs["variant"])
    for k, v in enumerate(sorted(set(variant[sel]), key=lambda s: int(s[1:]))):
        kept = np.mean(runs["grains"][rs & (rv == v)])   # the variant names the grown count / 2
        band(axs[0], sel & (variant == v), "RBD cake between planes, ~%.0f grains kept, one strain rate" % kept,
             "C%d" % (2 + k), "--")
    # the cake that repeats across the walls' axis: no edge to spread from
    sel = study == "study-compress-periodic"
    ps = np.array(runs["study"]) == "study-compress-periodic"
    for k, v in enumerate(sorted(set(variant[sel]))):
        kept = np.mean(runs["grains"][ps & (rv == v)])
        L, H = v.split("-")
        band(axs[0], sel & (variant == v), "RBD periodic across (no edge), L %s H %s um, ~%.0f grains"
             % (L[1:], H[1:], kept), "C%d" % (6 + k), "-")
    axs[0].legend(fontsize=7, loc="upper left")
    axs[0].set_title("seeds, walls and cake size", fontsize=9)
    sel = study == "study-compress-speed"
    for k, v in enumerate(sorted(set(variant[sel]))):
        band(axs[1], sel & (variant == v), "wall speed %s cm/s" % v[1:], "C%d" % k)
    sel = study == "study-compress-model"
    for v in sorted(set(variant[sel])):
        q = sel & (variant == v)
        axs[1].plot(P[q], phi[q], ":", label=v)
    axs[1].legend(fontsize=7, loc="upper left", ncol=2)
    axs[1].set_title("wall speed (seeds 1-3) and the model's parameters (seed 1)", fontsize=9)
    fig.tight_layout()
    return png(fig, outdir, "compression_studies")

def fig_size_profile(res, data_dir, outdir):
    """make studies: the RBD size study's phi at 1, 3 and 10 kPa against the
    grains kept, in PD08's 6 um cylinder and in cylinders that grow with
    the cake (half the cut's radius, the whole cut's), from the frames."""
    t = sandio.read_csv(os.path.join(res, "studies", "compression_profiles.csv"))
    runs = sandio.read_csv(os.path.join(res, "studies", "compression_runs.csv"))
    lab, lab_err, status = lab_fit(data_dir)
    st = np.array(t["study"]) == "study-compress-rbd-size"
    rst = np.array(runs["study"]) == "study-compress-rbd-size"
    variants = sorted(set(np.array(t["variant"])[st]), key=lambda v: int(v[1:]))
    grains = {v: np.mean(runs["grains"][rst & (np.array(runs["variant"]) == v)]) for v in variants}
    fig, axs = plt.subplots(1, 3, figsize=(12, 4), sharey=False)
    frac = np.round(t["radius_over_r0"], 3)
    first = np.array(t["cylinder"]) == "inner"   # the observer's 6 um cylinder
    for ax, P in zip(axs, (1e3, 3e3, 1e4)):
        for (what, sel0, col, dx) in [("6 um (PD08)", first, "C0", 0.96),
                                      ("half the cut's radius", ~first & (frac == 0.5), "C1", 1.0),
                                      ("the whole cut's radius", ~first & (frac == 1.0), "C2", 1.04)]:
            x, m, e = [], [], []
            for v in variants:
                sel = st & sel0 & (np.array(t["variant"]) == v) & (t["pressure_Pa"] == P)
                phi = t["phi"][sel]
                phi = phi[np.isfinite(phi)]
                if len(phi):
                    x.append(grains[v] * dx)   # side by side
                    m.append(phi.mean())
                    e.append(phi.std(ddof=1) if len(phi) > 1 else 0.0)
            ax.errorbar(x, m, yerr=e, fmt="o-", ms=4, capsize=2, color=col, label=what)
        # the cake without an edge (its whole slab), by its grains
        ps = np.array(runs["study"]) == "study-compress-periodic"
        col = {1e3: "phi_1kPa", 3e3: "phi_3kPa", 1e4: "phi_10kPa"}[P]
        pv = sorted(set(np.array(runs["variant"])[ps]))
        if pv:
            x, m, e = [], [], []
            for v in pv:
                q = ps & (np.array(runs["variant"]) == v)
                phi = runs[col][q]
                phi = phi[np.isfinite(phi)]
                if len(phi):
                    x.append(np.mean(runs["grains"][q]))
                    m.append(phi.mean())
                    e.append(phi.std(ddof=1) if len(phi) > 1 else 0.0)
            ax.errorbar(x, m, yerr=e, fmt="s", ms=5, capsize=2, color="C3",
                        label="periodic across (no edge; L, H: period, height in um)")
            for xx, mm, v in zip(x, m, pv):
                ax.annotate(v.replace("-", " "), (xx, mm), textcoords="offset points", xytext=(4, -3),
                            fontsize=6, color="C3")
        ax.axhline(lab(P), color="k", ls="--", label="laboratory fit (%s)" % status)
        ax.set_xscale("log")
        ax.set_xlabel("grains kept")
        ax.set_title("%g kPa" % (P / 1e3), fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    axs[0].set_ylabel("phi in the cylinder (mean +- sd, seeds)")
    h, l = axs[0].get_legend_handles_labels()
    fig.legend(h, l, fontsize=7, loc="lower center", ncol=3)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    return png(fig, outdir, "compression_size_profile")


def fig_box(res, data_dir, outdir):
    """Issue 14: P(phi) in the shrinking periodic box (validation run and,
    when make studies has run, its seeds and halved rate) beside the
    formulas of Tatsuuma et al. 2023 and Kataoka et al. 2013, the
    laboratory's omnidirectional fit, and the unidirectional cake."""
    m = sandio.read_csv(os.path.join(res, "box_models.csv"))
    c = sandio.read_csv(os.path.join(res, "box-compress", "compression.csv"))
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.8))
    ax, rx = axs
    phi = m["phi"]
    ax.loglog(phi, m["tatsuuma_Pa"], "k-", label="Tatsuuma et al. 2023, E_roll with R = r0/2 (sand's)")
    ax.loglog(phi, m["tatsuuma_r0_Pa"], "k--", lw=0.8, label="the same, E_roll with R = r0")
    low = np.isfinite(m["kataoka_Pa"])   # its range, compression_models.csv's phi_hi
    ax.loglog(phi[low], m["kataoka_Pa"][low], "k:", label="Kataoka et al. 2013, phi^3 (phi <= %.2g)" % phi[low].max())
    lab = np.isfinite(m["lab_omni_Pa"])
    ax.loglog(phi[lab], m["lab_omni_Pa"][lab], "-", color="C3", lw=2, alpha=0.6,
              label="laboratory, omnidirectional (Guttler et al. 2009 fit)")
    uni, _, ustatus = lab_fit(data_dir)
    p = np.logspace(1, 5, 200)
    ax.loglog(uni(p), p, "--", color="C3", lw=1, alpha=0.6, label="laboratory, unidirectional (%s)" % ustatus)
    try:
        k = sandio.read_csv(os.path.join(res, "cake-compress", "compression.csv"))
        P, f = blocks(k, ["pressure_Pa", "filling_factor"])
        x, y = binned(P[P > 0], f[P > 0])
        ax.loglog(y, x, "s", ms=3, color="C1", label="sand, unidirectional paper-size cake (median per 0.1 dex)")
    except (OSError, KeyError, ValueError):
        pass
    pos = c["pressure_Pa"] > 0
    ax.loglog(c["filling_factor"][pos], c["pressure_Pa"][pos], "-", color="C0", lw=1.5,
              label="sand, box-compress seed 1 at 1e4 1/s (the validation's quick variant)")
    # the studies (box-rate<R>-<seed>): seeds at the scene's rate, and half of it
    ratio = {}
    st = os.path.join(res, "studies")
    for d in sorted(os.listdir(st)) if os.path.isdir(st) else []:
        if d.startswith("box-rate") and os.path.exists(os.path.join(st, d, "compression.csv")):
            rate, seed = d[len("box-rate"):].rsplit("-", 1)
            ratio.setdefault(float(rate), []).append((int(seed), sandio.read_csv(os.path.join(st, d, "compression.csv"))))
    rates = sorted(ratio, reverse=True)
    for seed, t in ratio.get(rates[0], []) if rates else []:
        q = t["pressure_Pa"] > 0
        if seed > 1:
            ax.loglog(t["filling_factor"][q], t["pressure_Pa"][q], "-", color="C0", lw=0.6, alpha=0.5)
    if not ratio:   # no studies: the validation's quick run (seed 1 at 1e4 1/s)
        ratio, rates = {1e4: [(1, c)]}, [1e4]
    ax.set_xlim(0.04, 0.65)
    ax.set_xticks([0.05, 0.1, 0.2, 0.3, 0.4, 0.5])
    ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_ylim(1, 1e6)
    ax.set_xlabel("filling factor (grain volume / box volume)")
    ax.set_ylabel("pressure [Pa] (virial, mean per 1 % of phi)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title("440-grain PCA aggregate (0.6 um silica) in a shrinking periodic cube; thin: make studies' "
                 "seeds 2-5 at the scene's rate", fontsize=9)
    # P / Tatsuuma against phi, per seed and rate
    T = lambda f: np.interp(np.log(f), np.log(phi), m["tatsuuma_Pa"])
    for rate, col in zip(rates, ("C0", "C2", "C3")):
        for j, (seed, t) in enumerate(ratio[rate]):
            q = (t["filling_factor"] > 0.1) & (t["pressure_Pa"] > 0)
            rx.semilogy(t["filling_factor"][q], t["pressure_Pa"][q] / T(t["filling_factor"][q]), "-", color=col,
                        lw=0.8, alpha=0.8, label="%g 1/s, %d seed%s" % (rate, len(ratio[rate]), "s" * (len(ratio[rate]) > 1))
                        if j == 0 else None)
    rx.axhline(1, color="k")
    rx.axhspan(0.5, 2, color="k", alpha=0.08, label="a factor 2 (E_roll's radius unconfirmed)")
    rx.set_xlim(0.1, 0.55)
    rx.set_ylim(0.05, 20)
    rx.set_xlabel("filling factor")
    rx.set_ylabel("P / Tatsuuma et al. 2023 (R = r0/2)")
    rx.grid(True, which="both", alpha=0.3)
    rx.legend(fontsize=7, loc="upper left")
    rx.set_title("sand's pressure over the formula", fontsize=9)
    fig.tight_layout()
    return png(fig, outdir, "box_compression")


def fig_bench(path, outdir):
    """ns per grain-step against N from make bench (results/bench.csv): sand
    on 1 and 2 threads beside LAMMPS on 1 and 2 ranks (the rows with a
    LAMMPS figure, timed side by side), and sand's cost against N (the rows
    without, timed apart: a separate line, never joined to the others)."""
    rows = read(path)
    fig, ax = plt.subplots(figsize=(9.0, 4.2))
    for system, mark in [("pca", "o"), ("sc", "s")]:
        for th, ls in [("1", "-"), ("2", "--")]:
            r = sorted((row for row in rows if row["system"] == system and row["threads"] == th),
                       key=lambda row: num(row["grains"]))
            side = [row for row in r if row["lammps_ns_per_grain_step"]]
            alone = [row for row in r if not row["lammps_ns_per_grain_step"]]
            plural = "s" if th != "1" else ""
            if side:
                n = [num(row["grains"]) for row in side]
                ax.plot(n, [num(row["sand_ns_per_grain_step"]) for row in side], ls, marker=mark, color="C0",
                        label="sand %s, %s thread%s, beside LAMMPS" % (system, th, plural))
                ax.plot(n, [num(row["lammps_ns_per_grain_step"]) for row in side], ls, marker=mark, color="C3",
                        mfc="none", label="LAMMPS %s, %s rank%s" % (system, th, plural))
            if alone:
                ax.plot([num(row["grains"]) for row in alone], [num(row["sand_ns_per_grain_step"]) for row in alone],
                        ls, marker=mark, color="C2", label="sand %s, %s thread%s, cost against N" % (system, th, plural))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("grains N")
    ax.set_ylabel("wall time per grain-step [ns]")
    ax.set_title("make bench, %s, %s cores" % (rows[0]["date"], rows[0]["nproc"]) if rows else "make bench")
    # beside the axes: inside, it covered the 20,000-grain points
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    fig.tight_layout()
    return png(fig, outdir, "bench") + table(rows, list(rows[0].keys()) if rows else [])


def _val_rows(res):
    try:
        return {r["id"]: r for r in read(os.path.join(res, "validation.csv"))}
    except OSError:
        return {}


def _sound_lines(ax, res, data_dir, with_lab=True, chain=True):
    """PD08 fig. soundspeed's lines: the chain's normal-force speed (eq. 29,
    dashed), the rolling-spring chain (eq. 33, solid: PD08's k = 6 pi gamma;
    dotted: W07's k_r, sand's spring) and the laboratory's band (Teiser 2007)."""
    import re
    v = _val_rows(res)
    if chain and "cs-chain-inf-analytic" in v:
        ax.axhline(num(v["cs-chain-inf-analytic"]["analytic"]), color="k", ls="--", lw=1,
                   label="chain, normal force (PD08 eq. 29): %.4g m/s" % num(v["cs-chain-inf-analytic"]["analytic"]))
    if "cs-roll50-analytic" in v:
        c = num(v["cs-roll50-analytic"]["analytic"])
        ax.axhline(c, color="k", ls="-", lw=1, label="rolling, k = 6 pi gamma (PD08 eq. 33): %.3g m/s" % c)
    m = re.search(r"([0-9.]+) m/s with W07's", v.get("cs-rbd-weak-roll", {}).get("note", ""))
    if m:
        ax.axhline(float(m.group(1)), color="k", ls=":", lw=1, label="rolling, W07's k_r (sand's spring): %s m/s" % m.group(1))
    if with_lab:
        lab = sandio.read_csv(os.path.join(data_dir, "soundspeed_lab.csv"))
        c, e = lab["c_s_m_s"][0], lab["sigma_m_s"][0]
        ax.axhspan(c - e, c + e, facecolor="none", edgecolor="0.4", hatch="///", lw=0.5,
                   label="laboratory RBD cake (Teiser 2007): %g +- %g m/s" % (c, e))


def fig_soundspeed(res, data_dir, outdir):
    """PD08 fig. "soundspeed": each grain's distance / first-response time
    against its distance from the pushing wall, (a) the RBD cake pushed by
    5e-3 and 0.5 dyn (all seeds), (b) the CCP block (planes, wall grains);
    the far-end means (the farthest 20 %) as bars."""
    v = _val_rows(res)
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.8), sharey=True)
    for ax, sets, title in [
            (axs[0], [("sound-rbd-weak", "5e-3 dyn", "s", "C0", "cs-rbd-weak"),
                      ("sound-rbd-strong", "0.5 dyn", "^", "C3", "cs-rbd-strong")], "(a) RBD cake, ~290 grains, phi ~0.16"),
            (axs[1], [("sound-ccp", "planes", "s", "C2", "cs-ccp"),
                      ("sound-ccp-wallgrain", "100 um wall grains", "o", "C4", "cs-ccp-wallgrain")],
             "(b) CCP block, 512 grains, 5e-3 dyn")]:
        for scene, lab, mk, col, row in sets:
            t = sandio.read_csv(os.path.join(res, "sound_%s.csv" % scene))
            d, c = t["distance_cm"] * 1e4, t["speed_cm_s"] / 100
            ok = np.isfinite(c) & (c > 0)
            nseed = len(set(t["seed"]))
            ax.plot(d[ok], c[ok], mk, ms=2.5, alpha=0.35, color=col,
                    label="%s (%d grains%s)" % (lab, ok.sum(), ", %d cakes" % nseed if nseed > 1 else ""))
            if row in v:
                far = num(v[row]["simulated"])
                dmax = np.nanmax(d)
                ax.plot([0.8 * dmax, dmax], [far, far], "-", color=col, lw=3,
                        label="far-end mean %.3g m/s" % far)
        _sound_lines(ax, res, data_dir, with_lab=ax is axs[0])
        ax.set_yscale("log")
        ax.set_ylim(0.1, 3000)
        ax.set_xlabel("distance from the pushing wall [um]")
        ax.set_title(title, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6.5, loc="lower right")
    axs[0].set_ylabel("distance / first-response time [m/s]")
    fig.tight_layout()
    return png(fig, outdir, "soundspeed")


def fig_sound_force(res, data_dir, outdir):
    """make studies: c_s(F), the far-end mean over 5 cakes (+- sd) against
    the push force, at the fixed and the F-scaled threshold, two heights."""
    t = sandio.read_csv(os.path.join(res, "studies", "soundspeed_force.csv"))
    var = np.array(t["variant"])
    fig, ax = plt.subplots(figsize=(6.5, 4.6))
    for v, lab, col in [("fixed-h1", "threshold 0.05 delta0, 12 um cake", "C0"),
                        ("scaled-h1", "threshold 0.05 delta0 x F / 5e-3 dyn, 12 um", "C1"),
                        ("fixed-h2", "threshold 0.05 delta0, 24 um cake", "C2")]:
        sel = var == v
        if not sel.any():
            continue
        F = np.array(sorted(set(t["force_dyn"][sel])))
        m = np.array([np.nanmean(t["far_m_s"][sel & (t["force_dyn"] == f)]) for f in F])
        sd = np.array([np.nanstd(t["far_m_s"][sel & (t["force_dyn"] == f)], ddof=1) for f in F])
        ax.errorbar(F, m, yerr=sd, fmt="o-", ms=4, capsize=2, color=col, label=lab)
    _sound_lines(ax, res, data_dir, chain=False)
    ax.axvline(5e-3, color="0.5", lw=0.5)
    ax.axvline(0.5, color="0.5", lw=0.5)
    for x, lab in ((5e-3, " PD08 weak"), (0.5, " PD08 strong")):
        ax.text(x, 0.02, lab, fontsize=7, color="0.4", transform=ax.get_xaxis_transform())
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("push force [dyn]")
    ax.set_ylabel("far-end sound speed [m/s]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6.5, loc="upper left")
    ax.set_title("RBD cake (sound-rbd-weak) against the push force, %d cakes per point" % len(set(t["seed"])), fontsize=9)
    return png(fig, outdir, "soundspeed_force")


def fig_sound_phi(res, data_dir, outdir):
    """make studies: c_s(phi), cakes compressed quasi-statically and pushed
    by 5e-3 dyn beside an unpushed twin, with the power-law fit."""
    t = sandio.read_csv(os.path.join(res, "studies", "soundspeed_phi.csv"))
    st = np.array(t["state"])
    sel = t["twin"] == 1
    fig, ax = plt.subplots(figsize=(6.5, 4.6))
    ax.plot(t["phi"][sel], t["far_m_s"][sel], "o", ms=3, alpha=0.4, color="C0", label="one cake")
    groups = [("phi0", None)] + [("compressed", p) for p in (0.20, 0.25, 0.30, 0.35)]
    X, Y, E = [], [], []
    for s, p in groups:
        q = sel & (st == s) if p is None else sel & (st == s) & (np.abs(t["phi"] - p) < 0.01)
        if q.sum():
            X.append(np.nanmean(t["phi"][q]))
            Y.append(np.nanmean(t["far_m_s"][q]))
            E.append(np.nanstd(t["far_m_s"][q], ddof=1) if q.sum() > 1 else 0)
    ax.errorbar(X, Y, yerr=E, fmt="s-", color="C0", capsize=3, label="mean +- sd over cakes")
    X, Y = np.array(X), np.array(Y)
    if len(X) > 2:
        b, a = np.polyfit(np.log(X[1:]), np.log(Y[1:]), 1)
        xx = np.linspace(X[1], X[-1], 20)
        ax.plot(xx, np.exp(a) * xx ** b, "k--", lw=1, label="fit over the compressed: c ~ phi^%.2g" % b)
    _sound_lines(ax, res, data_dir, chain=False)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("filling factor")
    ax.set_xticks([0.15, 0.2, 0.25, 0.3, 0.35])
    ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_ylabel("far-end sound speed [m/s]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6.5)
    ax.set_title("RBD cake compressed (0.05 m/s), released, quenched, pushed by 5e-3 dyn", fontsize=9)
    return png(fig, outdir, "soundspeed_phi")

def table(rows, cols, cls=None):
    out = ["<table><tr>%s</tr>" % "".join("<th>%s</th>" % html.escape(c) for c in cols)]
    for r in rows:
        c = cls(r) if cls else ""
        out.append('<tr class="%s">%s</tr>' % (c, "".join("<td>%s</td>" % html.escape(r.get(k, "") or "") for k in cols)))
    out.append("</table>")
    return "\n".join(out)


def main():
    if len(sys.argv) != 4:
        sys.exit("usage: report.py RESULTS_DIR MEASUREMENTS_CSV OUT_DIR")
    res, data, outdir = sys.argv[1:]
    os.makedirs(outdir, exist_ok=True)
    parts = []
    for title, fn in [("Critical sticking velocity against grain size (PD08 fig. 1)", lambda: fig_vcrit(res, data, outdir)),
                      ("Vibration energy without and with damping (PD08 fig. 2)", lambda: fig_vibration(res, outdir)),
                      ("Coefficient of restitution", lambda: fig_restitution(res, outdir)),
                      ("Pulse along the chain", lambda: fig_chain(res, outdir)),
                      ("Work-precision: error against steps per period (the cost grows in proportion; the CPU of each run "
                       "is in the work-precision table)", lambda: fig_workprecision(res, outdir)),
                      ("Compression of the paper's cake against the laboratory (PD08 fig. compression)",
                       lambda: fig_compression(res, os.path.dirname(data), outdir)),
                      ("Cross-section of the cake (PD08 fig. cakecrosssection)", lambda: fig_cross_section(res, outdir)),
                      ("The cake under load (PD08 fig. setup)", lambda: fig_cake_frames(res, outdir)),
                      ("The filling factor across the cake: cylinders of growing radius on its axis",
                       lambda: fig_profile(res, outdir)),
                      ("Compression studies: seeds, walls, size, speed, model (make studies)",
                       lambda: fig_compression_studies(res, os.path.dirname(data), outdir)),
                      ("The size study: phi in PD08's cylinder and in cylinders that grow with the cake (make studies)",
                       lambda: fig_size_profile(res, os.path.dirname(data), outdir)),
                      ("Omnidirectional compression in a shrinking periodic box: P(phi) against Tatsuuma et al. 2023, "
                       "Kataoka et al. 2013 and the laboratory (issue 14)",
                       lambda: fig_box(res, os.path.dirname(data), outdir)),
                      ("Sound speed against distance in the pushed cake and block (PD08 fig. soundspeed)",
                       lambda: fig_soundspeed(res, os.path.dirname(data), outdir)),
                      ("Sound speed against the push force (make studies)",
                       lambda: fig_sound_force(res, os.path.dirname(data), outdir)),
                      ("Sound speed against the filling factor (make studies)",
                       lambda: fig_sound_phi(res, os.path.dirname(data), outdir))]:
        try:
            parts.append("<h2>%s</h2>\n%s" % (html.escape(title), fn()))
        except (OSError, KeyError, ValueError, IndexError) as e:
            parts.append("<h2>%s</h2><p class='fail'>missing: %s</p>" % (html.escape(title), html.escape(str(e))))
    bench = os.path.join(res, "bench.csv")
    if os.path.exists(bench):   # make bench, when it has been run
        parts.append("<h2>Speed: ns per grain-step against N, sand beside LAMMPS (make bench)</h2>\n%s" %
                     fig_bench(bench, outdir))
    val = read(os.path.join(res, "validation.csv"))
    st = lambda r: {"pass": "pass", "fail": "fail", "disagrees-with-paper": "finding"}.get(r["status"], "")
    n = {k: sum(1 for r in val if r["status"] == k) for k in ["pass", "fail", "disagrees-with-paper", "skipped"]}
    head = ("<p>%d cases: %d pass, %d fail, %d findings (the paper disagrees with the code and the analytic "
            "value), %d skipped.</p>" % (len(val), n["pass"], n["fail"], n["disagrees-with-paper"], n["skipped"]))
    vt = table(val, ["id", "quantity", "unit", "analytic", "reference", "simulated", "paper", "tolerance",
                     "tolerance_source", "paper_tolerance", "status", "note", "cpu_s", "analytic_formula"], st)
    studies = os.path.join(res, "studies", "validation.csv")
    if os.path.exists(studies):
        vt += ("<h2>Studies (make studies, %s)</h2>" % html.escape(os.path.abspath(studies)) +
               table(read(studies), ["id", "quantity", "simulated", "tolerance", "tolerance_source", "paper",
                                     "paper_tolerance", "status", "note", "cpu_s"], st))
    else:
        vt += "<p>No studies in %s: run make studies (hours) for the seed, size, speed and model studies.</p>" % (
            html.escape(os.path.join(res, "studies")))
    wp = table(read(os.path.join(res, "workprecision.csv")),
               ["study", "integrator", "steps_per_period", "dt_s", "value", "exact", "rel_error", "cpu_s", "observed_order"])
    try:
        ex = table(read(os.path.join(res, "extremes.csv")),
                   ["id", "what", "parameter", "unit", "expected", "got", "tolerance", "outcome", "message"],
                   lambda r: {"right": "pass", "WRONG": "fail"}.get(r["outcome"], "finding"))
    except OSError:
        ex = "<p>no extremes.csv</p>"
    # sand beside LAMMPS (validation/lammps/tangential.sh, cases_lammps.c)
    try:
        lm = table(read(os.path.join(res, "lammps.csv")),
                   ["case", "quantity", "unit", "sand", "lammps", "lammps_over_sand", "closed_form",
                    "closed_form_source", "difference"])
    except OSError:
        why = [r["note"] for r in val if r["id"].startswith("lammps-") and r["status"] == "skipped"]
        lm = "<p>not run: %s</p>" % html.escape(why[0] if why else "no lammps.csv")
    doc = """<!DOCTYPE html><html><head><meta charset="utf-8"><title>sand validation report</title>
<style>body{font-family:sans-serif;max-width:1400px;margin:auto}table{border-collapse:collapse;font-size:12px}
td,th{border:1px solid #bbb;padding:2px 4px;vertical-align:top}tr.pass td{background:#e8f6e8}
tr.fail td{background:#f8d0d0}tr.finding td{background:#fff2c8}img{max-width:100%%}</style></head><body>
<h1>sand: validation against theory, the CVODE reference and Paszun &amp; Dominik 2008</h1>
<h2>Validation table</h2>%s%s
%s
<h2>Extremes</h2>%s
<h2>sand beside LAMMPS (pair_style granular, the same model and initial state)</h2>%s
<h2>Work-precision table</h2>%s
</body></html>""" % (head, vt, "\n".join(parts), ex, lm, wp)
    tmp = os.path.join(outdir, "report.html.tmp")
    with open(tmp, "w") as f:
        f.write(doc)
    os.replace(tmp, os.path.join(outdir, "report.html"))
    print("wrote %s" % os.path.join(outdir, "report.html"))


if __name__ == "__main__":
    main()
