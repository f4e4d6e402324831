#pragma once
// icefrac-cylinder's options: the test (Options, what run() reads), what the command line adds
// to it (Config: the run folder, the snapshots, the angle in degrees), the defaults that depend
// on the mode, and the specimen and material the options describe.
#include <icefrac/bond/cpm.hpp>
#include <icefrac/bond/cpm_ice.hpp>
#include <icefrac/core/angle.hpp>

#include <scene/cli.hpp>
#include <scene/packing.hpp>
#include <scene/snapshots.hpp>

#include <CLI/CLI.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace icefrac::cylinder {

using T = double;
using V3 = Vec3<T>;

enum class Mode { compression, hyperboloid_tension, hyperboloid_compression };
enum class Loading { plates, ends };

inline const char* to_string(Mode m) {
  return m == Mode::compression ? "compression" : m == Mode::hyperboloid_tension ? "hyperboloid-tension" : "hyperboloid-compression";
}

/// Everything a run needs. Defaults are seed 002's (and Yade's uniax.py where the paper is silent).
struct Options {
  Mode mode = Mode::compression;
  Loading loading = Loading::plates;   // hyperboloids default to ends (set by the CLI)
  // specimen
  T radius = 1.5e-3;                  // element radius [m] (seed 002: 1.5 mm)
  T spread = 0;                       // relative radius spread [-] (Yade randomDensePack rRelFuzz)
  T length = 0.05;                    // [m]: 50 mm cylinder, 100 mm hyperboloid
  T diameter = 0.05;                  // [m]: maximum diameter
  T neck_ratio = 0.8;                 // hyperboloid neck radius / end radius [-]
  std::uint64_t seed = 1;
  int cell_spheres = 2000;            // spheres in the periodic packing cell (Yade spheresInCell)
  T packing_fraction = scene::yade_cell_fraction<T>; // solid fraction of that cell [-]
  std::string packing;                // import `x y z r` instead of generating
  int packing_axis = -1;              // axis of an imported packing (-1: longest extent)
  T interaction_factor = 1.5;         // bonds on the first step within factor (r1 + r2) [-]
  // material: seed 002, with Yade's meanings (docs/cpm.md)
  T young = 1.8e9;                    // bond modulus E [Pa]
  T ks_kn = 0.65;                     // Yade's "poisson" G/E [-]
  T friction_angle = deg(6.0);        // [rad]
  T eps0 = 1e-3;                      // epsCrackOnset [-]
  T rel_ductility = 1.1;              // [-]
  T cohesion = -1;                    // cohesion c0 [Pa] (Yade sigmaT); < 0: seed 002 eq 10, E eps0 tan(phi)
  T xi = 0;                           // equivStrainShearContrib [-]
  T density = -1;                     // [kg/m^3]; < 0: seed 002 eq 9 at the element radius
  // loading and integration
  T strain_rate = -1;                 // [1/s] magnitude; < 0: 2 (cylinder), 0.05 tension, 0.5 compression
  T cundall_damping = 0.4;            // Cundall non-viscous damping [-] (Yade uniax.py)
  T dt_safety = 0.8;                  // dt = safety * P-wave time step [-]
  T max_strain = -1;                  // stop at this |strain| [-]; < 0: 0.04 cylinder, 5e-3 hyperboloids
  T stop_ratio = -1;                  // stop when |stress| < ratio * |peak| after the peak; < 0: 0 cylinder, 0.5 hyperboloids
  long max_steps = 2'000'000;
  long stress_every = 1;              // peak taken on every n-th step (Yade's stressUpdateInterval is 10)
  T area = -1;                        // stress area [m^2]; < 0: initial cross-section (plates) or neck (ends)
  int threads = 0;                    // 0: OMP_NUM_THREADS if set, else every core (2 threads are 1.8x
                                      // faster than 1 on an idle 2-core machine, slower on a loaded one: pass 1 there)
};

/// The specimen of a mode, in the shape frame (axis z, base at z = 0).
inline scene::Shape<T> shape_of(const Options& o) {
  if (o.mode == Mode::compression) return scene::Shape<T>::cylinder(o.diameter, o.length);
  return scene::Shape<T>::hyperboloid(o.length, o.diameter / 2, o.neck_ratio * o.diameter / 2);
}

inline std::vector<scene::Sphere<T>> specimen(const Options& o) {
  if (!o.packing.empty()) return scene::to_specimen_frame(scene::read_packing<T>(o.packing), o.packing_axis);
  return scene::fill_shape(shape_of(o), o.radius, o.spread, o.seed, o.cell_spheres, o.packing_fraction);
}

/// The CPM material of the options (seed 002 eq 9 and 10 where not given).
inline CpmMaterial<T> material(const Options& o) {
  CpmMaterial<T> m = grinevich2023_ice<T>();
  m.young = o.young;
  m.poisson = o.ks_kn;
  m.friction_angle = o.friction_angle;
  m.eps_crack_onset = o.eps0;
  m.rel_ductility = o.rel_ductility;
  m.cohesion = o.cohesion >= 0 ? o.cohesion : cpm_cohesion_from_friction(o.young, o.eps0, o.friction_angle); // seed 002 eq 10
  m.equiv_strain_shear_contrib = o.xi;
  m.density = o.density > 0 ? o.density : grinevich_element_density(o.radius); // seed 002 eq 9
  return m;
}

/// The defaults that depend on the mode (the CLI calls this after parsing).
inline Options with_mode_defaults(Options o) {
  const bool cyl = o.mode == Mode::compression;
  if (o.strain_rate < 0) o.strain_rate = cyl ? 2.0 : o.mode == Mode::hyperboloid_tension ? 0.05 : 0.5;
  if (o.max_strain < 0) o.max_strain = cyl ? 0.04 : 5e-3;
  if (o.stop_ratio < 0) o.stop_ratio = cyl ? 0 : 0.5;
  return o;
}

/// What the command line sets besides Options.
struct Config {
  Options o;
  std::string mode = "compression";
  std::string loading;       ///< empty: plates for the cylinder, ends for hyperboloids
  std::string out = "runs/cylinder";
  std::string export_packing;
  double friction_deg = 6.0; ///< [deg]
  double snapshot_interval = -1; ///< [s] simulated; 0: none; < 0: 20 over the time to --max-strain
  bool quiet = false;
};

/// The options of icefrac-cylinder, bound to c, by group; every one shows its unit and default.
inline void add_options(CLI::App& app, Config& c) {
  using scene::in_range;
  Options& o = c.o;
  // the test
  app.add_option("--mode", c.mode, "compression (50 x 50 mm cylinder, seed 002), hyperboloid-tension, hyperboloid-compression (100 mm)")
      ->check(CLI::IsMember({"compression", "hyperboloid-tension", "hyperboloid-compression"}))->capture_default_str();
  app.add_option("--loading", c.loading, "plates (rigid plates, seed 002) or ends (end particles driven, Yade UniaxialStrainer)")
      ->check(CLI::IsMember({"plates", "ends"}))->default_str("plates (ends for hyperboloids)");
  // the specimen
  app.add_option("--particle-radius", o.radius, "particle (element) radius [m]")->check(in_range(1e-5, 1))->capture_default_str();
  app.add_option("--spread", o.spread, "relative radius spread [-], radii uniform in r(1 +- spread)")->check(in_range(0, 0.9))->capture_default_str();
  app.add_option("--length", o.length, "specimen length [m]")->check(in_range(1e-4, 10))->default_str("0.05 (0.1 hyperboloids)");
  app.add_option("--diameter", o.diameter, "specimen (maximum) diameter [m]")->check(in_range(1e-4, 10))->capture_default_str();
  app.add_option("--neck-ratio", o.neck_ratio, "hyperboloid neck radius / end radius [-]")->check(in_range(0.05, 0.99))->capture_default_str();
  app.add_option("--seed", o.seed, "packing seed [-]")->check(scene::non_negative_integer)->capture_default_str();
  app.add_option("--cell-spheres", o.cell_spheres, "spheres in the periodic packing cell [-]")->check(CLI::Range(50, 10000000))->capture_default_str();
  app.add_option("--packing-fraction", o.packing_fraction, "solid fraction of the periodic packing cell [-] (Yade's randomDensePack cell)")->check(CLI::Range(0.05, 0.66))->capture_default_str();
  app.add_option("--packing", o.packing, "read the specimen from a file, one sphere a line 'x y z r' [m] (yade.export.text)")->check(CLI::ExistingFile)->default_str("generate one");
  app.add_option("--packing-axis", o.packing_axis, "loading axis of an imported packing: 0, 1, 2 [-]")->check(CLI::Range(0, 2))->default_str("longest extent");
  app.add_option("--export-packing", c.export_packing, "write the specimen as 'x y z r' [m] (for ymport.text) and continue")->default_str("none");
  app.add_option("--interaction-factor", o.interaction_factor, "bonds on the first step within factor (r1 + r2) [-]")->check(in_range(1, 3.0))->capture_default_str();
  // the material (Yade's names in brackets)
  app.add_option("--young", o.young, "bond modulus E [Pa] (Yade young)")->check(in_range(1e6, 1e12))->capture_default_str();
  app.add_option("--ks-kn", o.ks_kn, "bond shear/normal stiffness ratio G/E [-] (Yade poisson)")->check(in_range(1e-3, 10))->capture_default_str();
  app.add_option("--friction-angle-deg", c.friction_deg, "friction angle phi [deg] (Yade frictionAngle)")->check(in_range(0, 89.0))->capture_default_str();
  app.add_option("--eps0", o.eps0, "crack onset strain eps0 [-] (Yade epsCrackOnset)")->check(in_range(1e-7, 0.1))->capture_default_str();
  app.add_option("--rel-ductility", o.rel_ductility, "eps_f / eps0 [-] (Yade relDuctility)")->check(in_range(1, 1e6))->capture_default_str();
  app.add_option("--cohesion", o.cohesion, "cohesion c0 [Pa] (Yade sigmaT)")->check(in_range(0, 1e10))->default_str("seed 002 eq 10: E eps0 tan(phi)");
  app.add_option("--xi", o.xi, "shear weight in the equivalent strain [-] (Yade equivStrainShearContrib)")->check(in_range(0, 1e3))->capture_default_str();
  app.add_option("--density", o.density, "particle density [kg/m^3]")->check(in_range(1, 1e5))->default_str("seed 002 eq 9: 276742 r + 1733.6");
  // loading, integration, stopping
  app.add_option("--strain-rate", o.strain_rate, "strain rate magnitude [1/s]")->check(in_range(1e-6, 1e3))->default_str("2 (0.05 hyperboloid tension, 0.5 compression)");
  app.add_option("--cundall-damping", o.cundall_damping, "Cundall non-viscous damping [-] (Yade NewtonIntegrator damping)")->check(in_range(0, 0.99))->capture_default_str();
  app.add_option("--dt-safety", o.dt_safety, "time step / P-wave time step [-]")->check(in_range(0.01, 0.99))->capture_default_str();
  app.add_option("--max-strain", o.max_strain, "stop at this |strain| [-]")->check(in_range(1e-6, 1))->default_str("0.04 (5e-3 hyperboloids)");
  app.add_option("--stop-ratio", o.stop_ratio, "stop when |stress| falls below ratio x peak [-] (0: never)")->check(in_range(0, 0.99))->default_str("0 (0.5 hyperboloids)");
  app.add_option("--max-steps", o.max_steps, "stop after this many steps [-]")->check(in_range(1, 1e9))->capture_default_str();
  app.add_option("--stress-every", o.stress_every, "take the peak on every n-th step only [-] (Yade UniaxialStrainer: 10)")->check(in_range(1, 1e9))->capture_default_str();
  app.add_option("--area", o.area, "cross-section for the stress [m^2]")->check(in_range(1e-10, 100))->default_str("cylinder section, hyperboloid neck");
  app.add_option("--threads", o.threads, "OpenMP threads [-] (0: OMP_NUM_THREADS if set, else all cores; results are identical for any count)")->check(CLI::Range(0, 1024))->capture_default_str();
  // output
  app.add_option("--out", c.out, "run folder")->check(scene::non_empty)->capture_default_str();
  scene::add_snapshot_option(app, c.snapshot_interval, "20 over the time to --max-strain, --max-strain / --strain-rate / 20");
  app.add_flag("--quiet", c.quiet, "no progress line");
}

/// The simulated time to --max-strain [s]: the run's length unless a stress drop or --max-steps
/// stops it first.
inline double time_to_max_strain(const Options& o) { return o.max_strain / o.strain_rate; }

/// c.o completed from the command line: the mode, the angle in radians, the mode's defaults.
inline void resolve(const CLI::App& app, Config& c) {
  static const std::map<std::string, Mode> modes{{"compression", Mode::compression},
                                                 {"hyperboloid-tension", Mode::hyperboloid_tension},
                                                 {"hyperboloid-compression", Mode::hyperboloid_compression}};
  Options& o = c.o;
  o.mode = modes.at(c.mode);
  o.friction_angle = deg(c.friction_deg);
  const bool hyper = o.mode != Mode::compression;
  if (hyper && app.count("--length") == 0) o.length = 0.1; // seed 002's hyperboloid
  o.loading = c.loading.empty() ? (hyper ? Loading::ends : Loading::plates) : (c.loading == "ends" ? Loading::ends : Loading::plates);
  o = with_mode_defaults(o);
  if (c.snapshot_interval < 0) c.snapshot_interval = time_to_max_strain(o) / 20; // 20 snapshots a run
  scene::check_snapshot_interval(app, c.snapshot_interval, time_to_max_strain(o), "--max-strain / --strain-rate");
}

} // namespace icefrac::cylinder
