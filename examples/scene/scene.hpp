#pragma once
// The scene kit: a small DEM toolkit the example drivers share (namespace icefrac::scene).
// A step of a bonded-particle scene, with the force laws supplied by the driver:
//
//   Particles<T> p = to_particles(fill_shape(Shape<T>::cylinder(d, h), r, spread, seed), rho);
//   Interactions<T, MyBond> bonds;                          // MyBond: the law's per-bond state
//   for (Pair pr : bond_pairs(spheres, T(1.5))) bonds.add(pr, MyBond{...});
//   Plate<T> lid(2, -1, top, -v);                           // rigid plate, prescribed speed
//   auto nw = Newton<T>::make(0.4);                          // Cundall damping (Yade)
//   T dt = 0.8 * p_wave_time_step(p, E);
//   for (...) {
//     reset_forces(p);
//     bonds.compute_spheres(p, dt, my_law);                 // PairForce my_law(k, SphereContact, MyBond&)
//     bonds.apply(p);                                        // deterministic per-particle sums
//     lid.apply(p, dt, WallContact<T>::make(E, G / E, phi)); // or any law(q, PlateContact, Vec3&)
//     leapfrog(p, nw, dt);
//     lid.move(dt);                                          // lid.reaction: force on the plate
//   }
//
// A scene whose bonds never change pairs after the first step may keep them in SortedBonds
// (sorted_bonds.hpp), which sums each particle's bonds in the bond loop (the cylinder's step).
// 2D scenes (discs) set Newton::planar; non-spherical bodies use Interactions::compute with
// their own geometry and set principal inertia (the integrator then solves Euler's equations).
// Output: OutputFile, write_file_atomic, CsvWriter, Progress, plot_csv (output.hpp); the
// snapshots ParaView opens as a time series, PolyData, Snapshots (vtk.hpp);
// catch_interrupt / interrupt_requested for SIGINT and SIGTERM, NonFiniteState (stop.hpp);
// the memory and output budgets of a run (budget.hpp).
#include "integrator.hpp"
#include "interactions.hpp"
#include "neighbours.hpp"
#include "output.hpp"
#include "packing.hpp"
#include "parallel.hpp"
#include "particles.hpp"
#include "plates.hpp"
#include "sorted_bonds.hpp"
#include "vtk.hpp"
