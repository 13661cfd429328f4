#!/usr/bin/env python3
"""compare-compression.py SAND_RUN_DIR LAMMPS_DIR LOG PHI_CSV — a compression
scene under `sand run` beside the same scene under sand-lammps: the
pressure on the moving wall against its travel, and the filling factor at
1 and 3 kPa, both codes processed alike.

Both pressures are the moving wall's force over S sampled every ~1e-7 s
(sand: series.csv F_wall<k>_dyn; sand-lammps: the thermo's v_w<k>f), as a
running mean over 0.1 um of travel; the filling factor is sand's
observer's (compression.csv) for sand, and sand-lammps-phi's on the
frames for sand-lammps (PHI_CSV: sand-lammps-phi LAMMPS_DIR/scene.cfg
LAMMPS_DIR/frames.lammpstrj), linear in travel between frames; LOG is
sand-lammps's log. Prints one line per quantity."""
import math
import re
import sys


def rows(path):
    names, out = None, []
    for line in open(path):
        if line.startswith('#') or not line.strip():
            continue
        f = line.strip().split(',')
        if names is None:
            names = f
            continue
        if len(f) == len(names):   # (a run still writing ends in a partial line)
            out.append([float(x) if x not in ('', 'nan') else math.nan for x in f])
    return names, out


def col(names, data, name):
    k = names.index(name)
    return [r[k] for r in data]


def first_crossing(travel, p, target, window):
    """The travel at which the running mean of p over `window` first reaches target."""
    j = 0
    s = 0.0
    for i in range(len(travel)):
        s += p[i]
        while travel[i] - travel[j] > window:
            s -= p[j]
            j += 1
        if s / (i - j + 1) >= target:
            return travel[i]
    return math.nan


def interp(x, xs, ys):
    for i in range(1, len(xs)):
        if xs[i] >= x:
            t = (x - xs[i - 1]) / (xs[i] - xs[i - 1])
            return ys[i - 1] + t * (ys[i] - ys[i - 1])
    return math.nan


def main():
    sdir, ldir, logpath, phi_csv = sys.argv[1:5]
    deck = open(ldir + '/in.sand').read()
    m = re.search(r'variable +P equal ([-0-9.e+]+)\*v_w(\d)f/([0-9.e+-]+)\*0\.1', deck)
    sign, k, area = float(m.group(1)), int(m.group(2)), float(m.group(3))
    # sand: the series' wall force, the observer's travel and filling factor
    sn, sd = rows(sdir + '/series.csv')
    cn, cd = rows(sdir + '/compression.csv')
    t_s = col(sn, sd, 'time_s')
    f_s = col(sn, sd, 'F_wall%d_dyn' % k)
    tc, travel_c, phi_c = col(cn, cd, 'time_s'), col(cn, cd, 'travel_cm'), col(cn, cd, 'filling_factor')
    v = travel_c[-1] / tc[-1]   # the wall's speed
    trav_s = [t * v for t in t_s]
    p_s = [sign * f / area * 0.1 for f in f_s]
    # sand-lammps: the thermo rows (step time ... v_w0x v_w0f v_w1x v_w1f)
    log = open(logpath).read().splitlines()
    trav_l, p_l, on = [], [], False
    x0 = None
    for line in log:
        w = line.split()
        if w[:2] == ['Step', 'Time']:
            on, ncol = True, len(w)
            continue
        if line.startswith('Loop time'):
            on = False
        if on and len(w) == ncol:
            try:
                vals = [float(x) for x in w]
            except ValueError:
                continue
            xw, fw = vals[-4 + 2 * k], vals[-3 + 2 * k]
            if x0 is None:
                x0 = xw
            trav_l.append(abs(xw - x0))
            p_l.append(sign * fw / area * 0.1)
    pn, pd = rows(phi_csv)
    trav_f, phi_f = col(pn, pd, 'travel_cm'), col(pn, pd, 'filling_factor')
    window = 1e-5   # 0.1 um of travel
    print('# pressure: running mean over 0.1 um of travel; filling factor: sand observer / frames of sand-lammps')
    n = min(len(trav_s), len(trav_l))
    print('sand samples %d, sand-lammps samples %d, travel reached %.3g / %.3g um' % (
        len(trav_s), len(trav_l), trav_s[-1] * 1e4, trav_l[-1] * 1e4))
    for target in (1e3, 3e3):
        ts = first_crossing(trav_s, p_s, target, window)
        tl = first_crossing(trav_l, p_l, target, window)
        ps = interp(ts, travel_c, phi_c)
        pl = interp(tl, trav_f, phi_f)
        pls = interp(tl, travel_c, phi_c)
        print('P = %g Pa: travel sand %.4f um, sand-lammps %.4f um; phi sand %.4f, sand-lammps %.4f '
              '(sand-lammps frames at sand\'s travel %.4f)' % (target, ts * 1e4, tl * 1e4, ps, pl,
                                                               interp(ts, trav_f, phi_f)))
    # the force/travel curves, binned by 0.5 um
    print('travel_um, P_sand_Pa, P_sand_lammps_Pa (bin means over 0.5 um)')
    b = 5e-5
    nb = int(min(trav_s[-1], trav_l[-1]) / b)
    for i in range(nb):
        a = [p for t, p in zip(trav_s, p_s) if i * b <= t < (i + 1) * b]
        c = [p for t, p in zip(trav_l, p_l) if i * b <= t < (i + 1) * b]
        if a and c:
            print('%.2f, %.1f, %.1f' % ((i + 0.5) * b * 1e4, sum(a) / len(a), sum(c) / len(c)))


if __name__ == '__main__':
    main()
