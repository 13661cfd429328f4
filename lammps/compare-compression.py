#!/usr/bin/env python3
"""compare-compression.py SAND_RUN_DIR LAMMPS_DIR PHI_CSV — a compression
scene under `sand run` beside the same scene under sand-lammps: the
filling factor at 300 Pa, 1, 3 and 10 kPa as the validation measures it
(validation/val_compress.c: the on-curve windows in blocks of 100, the
median pressure and filling factor of each block, the median over the
blocks in 0.1 dex of pressure), and the pressure against the travel.

sand: SAND_RUN_DIR/compression.csv (its observer). sand-lammps: the
windows of LAMMPS_DIR/compression-lammps.csv (fix sand/contacts
compress: the largest push of the moving wall in each window, its
contacts) and the filling factor of its frames (PHI_CSV, from
sand-lammps-phi LAMMPS_DIR/scene.cfg LAMMPS_DIR/frames.lammpstrj), linear
in travel between frames. The same interpolation applied to sand's own
filling factor at the frames' travels gives the interpolation's error."""
import math
import sys

BLOCK, DEX, BIN_MIN, START = 100, 0.1, 3, 5
PRESSURES = (300, 1e3, 3e3, 1e4)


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


def median(a):
    a = sorted(a)
    return a[len(a) // 2] if a else math.nan


def interp(x, xs, ys):
    for i in range(1, len(xs)):
        if xs[i] >= x:
            t = (x - xs[i - 1]) / (xs[i] - xs[i - 1])
            return ys[i - 1] + t * (ys[i] - ys[i - 1])
    return math.nan


def phi_at(p, phi, contacts):
    """val_compress.c's measure: blocks of on-curve windows, bins of 0.1 dex."""
    bp, bf, wp, wf, on = [], [], [], [], False
    for pi, fi, ci in zip(p, phi, contacts):
        on = on or ci >= START
        if not on:
            continue
        wp.append(pi)
        wf.append(fi)
        if len(wp) == BLOCK:
            bp.append(median(wp))
            bf.append(median(wf))
            wp, wf = [], []
    out = []
    for target in PRESSURES:
        lp = math.log10(target)
        sel = [f for q, f in zip(bp, bf) if q > 0 and lp - DEX / 2 <= math.log10(q) < lp + DEX / 2]
        out.append((median(sel) if len(sel) >= BIN_MIN else math.nan, len(sel)))
    return out


def main():
    sdir, ldir, phi_csv = sys.argv[1:4]
    cn, cd = rows(sdir + '/compression.csv')
    t_s, trav_s = col(cn, cd, 'time_s'), col(cn, cd, 'travel_cm')
    p_s, phi_s, c_s = col(cn, cd, 'pressure_Pa'), col(cn, cd, 'filling_factor'), col(cn, cd, 'wall_contacts')
    v = trav_s[-1] / t_s[-1]
    ln, ld = rows(ldir + '/compression-lammps.csv')
    t_l, p_l, c_l = col(ln, ld, 'time_s'), col(ln, ld, 'pressure_Pa'), col(ln, ld, 'wall_contacts')
    trav_l = [t * v for t in t_l]
    fn, fd = rows(phi_csv)
    trav_f, phi_f = col(fn, fd, 'travel_cm'), col(fn, fd, 'filling_factor')
    phi_l = [interp(x, trav_f, phi_f) for x in trav_l]
    # sand's own filling factor, sampled at the frames' travels and interpolated alike
    phi_s_frames = [interp(x, trav_s, phi_s) for x in trav_f]
    phi_s_interp = [interp(x, trav_f, phi_s_frames) for x in trav_s]
    print('windows: sand %d (to %.3f um), sand-lammps %d (to %.3f um); frames %d' % (
        len(p_s), trav_s[-1] * 1e4, len(p_l), trav_l[-1] * 1e4, len(trav_f)))
    same = sum(1 for a, b in zip(p_s, p_l) if a == b)
    n = min(len(p_s), len(p_l))
    dev = max((abs(a - b) for a, b in zip(p_s, p_l)), default=math.nan)
    first = next((k for k in range(n) if p_s[k] != p_l[k]), n)
    print('window pressures: %d of %d identical, the first difference in window %d (%.3f um), largest |dP| %.3g Pa' % (
        same, n, first, trav_s[min(first, n - 1)] * 1e4, dev))
    fd_max = max((abs(interp(x, trav_s, phi_s) - f) for x, f in zip(trav_f, phi_f) if x <= trav_s[-1]),
                 default=math.nan)
    print('filling factor of the frames against sand\'s observer at the same travel: largest difference %.2g' % fd_max)
    a = phi_at(p_s, phi_s, c_s)
    b = phi_at(p_l, phi_l, c_l)
    c = phi_at(p_s, phi_s_interp, c_s)
    for k, target in enumerate(PRESSURES):
        print('phi(%g Pa): sand %.4f (%d blocks), sand-lammps %.4f (%d blocks), sand interpolated from frames %.4f' % (
            target, a[k][0], a[k][1], b[k][0], b[k][1], c[k][0]))


if __name__ == '__main__':
    main()
