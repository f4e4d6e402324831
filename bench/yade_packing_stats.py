# Statistics of Yade's pack.randomDensePack (periodic, spheresInCell = 2000, rRelFuzz = 0, as
# bench/yade_uniax.py) on one specimen and one seed: solid fraction of the specimen and of the
# compacted periodic cell, particles per volume, bonds per particle within 1.5 (r1 + r2)
# (Yade's CPM interactionDetectionFactor on the first step), radius distribution.
# Also the homogeneity of the compacted cell: the index of dispersion (variance / mean) of the
# number of sphere centres in boxes 2 and 3 diameters wide that tile the cell (as
# icefrac::scene::number_dispersion: m = round(cell side / window) boxes a side, the mean over
# the 8 partitions shifted by 0 or half a box along each axis).
# Run: yade -j1 -n -x bench/yade_packing_stats.py OUT.json SHAPE SEED [PACKING.txt [CELL.txt]]
# (PACKING.txt: also write the specimen as 'x y z r', for icefrac-cylinder --packing;
#  CELL.txt: the compacted periodic cell, '#cell X Y Z' then 'x y z r')
#   SHAPE: hyperboloid (seed 002: L = 0.1 m, end radius L/4, neck ratio 0.8) or
#          cylinder (50 x 50 mm); element radius 1.5e-3 m (both drivers' default).
import json, math, os, pickle, sqlite3, sys, tempfile, time
import numpy
from yade import pack

out, shape, seed = sys.argv[1], sys.argv[2], int(sys.argv[3])
r, cell_spheres, factor = 1.5e-3, 2000, 1.5
if shape == 'hyperboloid':
    L, R, neck = 0.1, 0.025, 0.8
    pred = pack.inHyperboloid((0, 0, -.5 * L), (0, 0, .5 * L), R, neck * R)
    a = neck * R
    c2 = (L / 2)**2 / ((R / a)**2 - 1)
    volume = math.pi * a * a * (L + 2 * (L / 2)**3 / (3 * c2))
elif shape == 'cylinder':
    L, R = 0.05, 0.025
    pred = pack.inCylinder((0, 0, 0), (0, 0, L), R)
    volume = math.pi * R * R * L
else:
    sys.exit('shape must be hyperboloid or cylinder, got ' + shape)

def bonds(c, rad, box=None):
    """Pairs with |xi - xj| < factor (ri + rj); box: periodic cell sizes (minimum image)."""
    n, count = len(c), 0
    for i in range(n - 1):
        d = c[i + 1:] - c[i]
        if box is not None:
            d -= box * numpy.round(d / box)
        count += int(numpy.sum(numpy.einsum('ij,ij->i', d, d) < (factor * (rad[i + 1:] + rad[i]))**2))
    return count

db = os.path.join(tempfile.mkdtemp(), 'memo.sqlite')  # a fresh db: keeps the compacted cell, never reuses one
t0 = time.time()
sp = pack.randomDensePack(pred, radius=r, spheresInCell=cell_spheres, rRelFuzz=0, seed=seed, memoizeDb=db,
                          returnSpherePack=True)
wall = time.time() - t0
if len(sys.argv) > 4:
    with open(sys.argv[4], 'w') as f:
        f.write('#format x_y_z_r\n')
        for x, rr in sp:
            f.write('%.17g %.17g %.17g %.17g\n' % (x[0], x[1], x[2], rr))
c = numpy.array([[float(x) for x in s[0]] for s in sp])
rad = numpy.array([float(s[1]) for s in sp])
n = len(rad)
b = bonds(c, rad)
row = sqlite3.connect(db).execute('select dimx, dimy, dimz, pack from packings').fetchone()
cell = numpy.array(row[:3], dtype=float)
cl = pickle.loads(row[3])
cc = numpy.array([[float(x) for x in s[0]] for s in cl])
cr = numpy.array([float(s[1]) for s in cl])
cb = bonds(cc, cr, cell)

def dispersion(c, cell, window):
    m = numpy.maximum(1, numpy.round(cell / window)).astype(int)
    out = []
    for o in numpy.ndindex(2, 2, 2):
        idx = numpy.floor(numpy.mod(c / cell * m + 0.5 * numpy.array(o), m)).astype(int) % m
        counts = numpy.bincount((idx[:, 0] * m[1] + idx[:, 1]) * m[2] + idx[:, 2], minlength=int(m.prod()))
        out.append(counts.var() / counts.mean())
    return float(numpy.mean(out))

if len(sys.argv) > 5:
    with open(sys.argv[5], 'w') as f:
        f.write('#cell %.17g %.17g %.17g\n' % tuple(cell))
        for x, rr in zip(cc, cr):
            f.write('%.17g %.17g %.17g %.17g\n' % (x[0], x[1], x[2], rr))
res = dict(shape=shape, seed=seed, length_m=L, end_radius_m=R, neck_ratio=neck if shape == 'hyperboloid' else 1.0,
           radius_m=r, spheres_in_cell=cell_spheres, interaction_factor=factor, specimen_volume_m3=volume,
           particles=n, solid_fraction=float(numpy.sum(4 / 3 * math.pi * rad**3) / volume),
           particles_per_m3=n / volume, bonds=b, bonds_per_particle=b / n,
           radius_mean_m=float(rad.mean()), radius_std_m=float(rad.std()), radius_min_m=float(rad.min()),
           radius_max_m=float(rad.max()), cell_size_m=cell.tolist(), cell_particles=len(cr),
           cell_solid_fraction=float(numpy.sum(4 / 3 * math.pi * cr**3) / cell.prod()), cell_bonds_per_particle=cb / len(cr),
           cell_dispersion_2d=dispersion(cc, cell, 4 * r), cell_dispersion_3d=dispersion(cc, cell, 6 * r),
           wall_time_s=wall)
res['porosity'] = 1 - res['solid_fraction']
json.dump(res, open(out, 'w'), indent=1)
print(res)
O.exitNoBacktrace() if hasattr(O, 'exitNoBacktrace') else sys.exit(0)
