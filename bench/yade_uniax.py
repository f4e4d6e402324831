# Yade half of bench/yade_side_by_side.sh: seed 002's ice CPM parameters on a hyperboloid
# packed by randomDensePack, exported as 'x y z r', then Yade's uniaxial tension and
# compression (UniaxialStrainer, as examples/concrete/uniax.py) on that packing.
# Run: yade -j1 -n -x bench/yade_uniax.py OUTDIR LENGTH NECK_RATIO RADIUS [SEED]
# (SEED: randomDensePack's seed; default -1, a new packing every run)
# Writes OUTDIR/packing.txt and OUTDIR/yade_{tension,compression}.json.
import json, math, sys, time
from yade import pack, export, ymport, utils

out, L, neck, r = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
seed = int(sys.argv[5]) if len(sys.argv) > 5 else -1
E, ratio, phi, eps0, duct = 1.8e9, 0.65, math.radians(6), 1e-3, 1.1
sigmaT = E * eps0 * math.tan(phi)                        # seed 002 eq 10
rho = 276742 * r + 1733.6                                 # seed 002 eq 9
R = 0.25 * L                                              # end radius: diameter = L/2

def material():
    return O.materials.append(CpmMat(young=E, poisson=ratio, frictionAngle=phi, sigmaT=sigmaT,
                                     epsCrackOnset=eps0, relDuctility=duct, density=rho))

mat = material()
sp = pack.randomDensePack(pack.inHyperboloid((0, 0, -.5 * L), (0, 0, .5 * L), R, neck * R),
                          spheresInCell=2000, radius=r, seed=seed, returnSpherePack=True)
sp.toSimulation(material=mat)
export.text(out + '/packing.txt')

def run(mode):
    O.reset()
    m = material()
    O.bodies.append(ymport.text(out + '/packing.txt', material=m))  # same bodies, same order
    f = utils.uniaxialTestFeatures()
    neg, pos, axis, area = f['negIds'], f['posIds'], f['axis'], f['area']
    O.dt = .8 * utils.PWaveTimeStep()
    rate = .05 if mode == 'tension' else -.5
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.5, label='is2aabb')], verletDist=.05 * r),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=1.5, label='ss2sc')],
                        [Ip2_CpmMat_CpmMat_CpmPhys()], [Law2_ScGeom_CpmPhys_Cpm()]),
        NewtonIntegrator(damping=.4),
        UniaxialStrainer(strainRate=rate, axis=axis, asymmetry=0, posIds=pos, negIds=neg, crossSectionArea=area,
                         blockDisplacements=False, blockRotations=False, setSpeeds=True, label='strainer'),
    ]
    O.step()
    ss2sc.interactionDetectionFactor = 1.
    is2aabb.aabbEnlargeFactor = 1.
    bonds = sum(1 for i in O.interactions if i.isReal)
    peak, eps_peak = 0., 0.
    t0, c0 = time.time(), time.process_time()  # process CPU time too: on a shared machine wall time counts the others' turns
    while True:  # the stop rule of icefrac-cylinder: half the peak, once past eps0/4; or |strain| 5e-3
        O.run(10, True)  # avgStress is refreshed every stressUpdateInterval = 10 steps
        s, e = strainer.avgStress, strainer.strain
        if abs(s) > abs(peak):
            peak, eps_peak = s, e
        if (abs(s) < .5 * abs(peak) and abs(e) > abs(eps_peak) and abs(e) > eps0 / 4) or abs(e) > 5e-3 or O.iter > 400000:
            break
    wall, cpu = time.time() - t0, time.process_time() - c0
    res = dict(mode=mode, particles=len(O.bodies), bonds=bonds, steps=O.iter, dt_s=O.dt, area_m2=area,
               peak_stress_pa=peak, strain_at_peak=eps_peak, wall_time_s=wall,
               ns_per_bond_step=wall * 1e9 / (O.iter * bonds), cpu_ns_per_bond_step=cpu * 1e9 / (O.iter * bonds), axis=axis, neg=len(neg), pos=len(pos))
    json.dump(res, open(out + '/yade_%s.json' % mode, 'w'), indent=1)
    print(res)

run('tension')
run('compression')
O.exitNoBacktrace() if hasattr(O, 'exitNoBacktrace') else sys.exit(0)
