#!/usr/bin/python3
# Fabric of hyperboloid specimens ('x y z r' files: icefrac-cylinder --export-packing, or the
# specimens bench/yade_packing_stats.sh leaves): what differs between packings of the same
# porosity and bond count. Seed 002's hyperboloid (L = 0.1 m, end radius L/4, neck ratio 0.8).
#   bench/packing_fabric.py LABEL=FILE[,FILE...] ...     (needs python3-numpy)
# Prints, mean +- std over each label's files: bonds per particle within 1.5 (r1 + r2); pairs
# per particle from 1 % overlap to 0.1 % gap (contacts); rattlers (no contact); centres within
# 1.5 r of the lateral surface; bonds crossing a plane z per m^2 of section along the neck
# (+-15 mm: weakest plane, mean, plane-to-plane std); <n_z^2> of the bonds.
import math, statistics, sys
try:
    import numpy as np
except ImportError:
    sys.exit('packing_fabric.py needs numpy (apt-get install python3-numpy)')

L, R, NECK, FACTOR = 0.1, 0.025, 0.8, 1.5
A = NECK * R
C2 = (L / 2)**2 / ((R / A)**2 - 1)


def section(z):
    return A * np.sqrt(1 + (z - L / 2)**2 / C2)


def load(f):
    d = np.loadtxt(f, comments='#', ndmin=2)
    c, r = d[:, :3].copy(), d[:, 3]
    lo, hi = (c - r[:, None]).min(0), (c + r[:, None]).max(0)
    c[:, 0] -= (lo[0] + hi[0]) / 2
    c[:, 1] -= (lo[1] + hi[1]) / 2
    c[:, 2] -= (lo[2] + hi[2]) / 2 - L / 2  # axis z, mid-length at L/2 (Yade's are centred on 0)
    return c, r


def fabric(f):
    c, r = load(f)
    n = len(r)
    i_s, j_s = [], []
    for i in range(n - 1):
        d = c[i + 1:] - c[i]
        k = np.nonzero(np.einsum('ij,ij->i', d, d) < (FACTOR * (r[i + 1:] + r[i]))**2)[0]
        i_s.append(np.full(len(k), i))
        j_s.append(i + 1 + k)
    i, j = np.concatenate(i_s), np.concatenate(j_s)
    dist = np.linalg.norm(c[j] - c[i], axis=1)
    gap = dist / (r[i] + r[j]) - 1
    nz = (c[j, 2] - c[i, 2]) / dist
    touch = (gap > -0.01) & (gap < 0.001)
    z = np.bincount(i[touch], minlength=n) + np.bincount(j[touch], minlength=n)
    lo, hi = np.minimum(c[i, 2], c[j, 2]), np.maximum(c[i, 2], c[j, 2])
    planes = np.linspace(L / 2 - 0.015, L / 2 + 0.015, 121)
    cross = np.array([np.count_nonzero((lo < z0) & (hi > z0)) / (math.pi * section(z0)**2) for z0 in planes])
    depth = (section(c[:, 2]) - np.hypot(c[:, 0], c[:, 1])) / r
    return {'bonds per particle': len(i) / n, 'contacts per particle': touch.sum() / n, 'rattlers': float(np.mean(z == 0)),
            'surface centres (< 1.5 r)': float(np.count_nonzero(depth < 1.5)), 'neck weakest [1/m^2]': cross.min(),
            'neck mean [1/m^2]': cross.mean(), 'neck plane std [1/m^2]': cross.std(), '<n_z^2>': float(np.mean(nz**2))}


rows = {}
for arg in sys.argv[1:]:
    label, _, files = arg.partition('=')
    rows[label] = [fabric(f) for f in files.split(',')]
if not rows:
    sys.exit(__doc__ if __doc__ else 'usage: packing_fabric.py LABEL=FILE[,FILE...] ...')
keys = list(next(iter(rows.values()))[0])
print('| quantity | ' + ' | '.join(f'{k} ({len(v)})' for k, v in rows.items()) + ' |')
print('|---' * (len(rows) + 1) + '|')
for key in keys:
    cells = []
    for v in rows.values():
        a = [x[key] for x in v]
        cells.append(f'{statistics.fmean(a):.4g} +- {statistics.stdev(a) if len(a) > 1 else 0:.2g}')
    print(f'| {key} | ' + ' | '.join(cells) + ' |')
