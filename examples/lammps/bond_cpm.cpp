#include "bond_cpm.hpp"

#include <icefrac/adapters/pack.hpp>
#include <icefrac/bond/shear_strain.hpp>
#include <icefrac/core/angle.hpp>
#include <icefrac/core/error.hpp>

#include <cmath>
#include <cstring>
#include <numbers>
#include <span>
#include <string>

#include <mpi.h>

using namespace LAMMPS_NS;

namespace icefrac::lammps {
namespace {
using V3 = Vec3<double>;
V3 load(const double* p) { return {p[0], p[1], p[2]}; }
void store(double* p, const V3& v) { p[0] = v[0], p[1] = v[1], p[2] = v[2]; }
// CpmState <-> the first packed_size slots of a record (icefrac/adapters/pack.hpp's layout)
constexpr std::size_t cpm_size = packed_size<CpmState<double>>;
static_assert(cpm_size == Slot::eps_t, "the record's CPM state is the packed CpmState");
// read field by field in pack.hpp's order (kappa, omega, eps_n_pl, eps_t_pl): unpack() is not
// inlined, and its call is 4 % of a bond-step
CpmState<double> unpack_state(const double* r) { return {r[0], r[1], r[2], V3(r[3], r[4], r[5])}; }
void pack_state(double* r, const CpmState<double>& s) { pack(s, std::span<double, cpm_size>(r, cpm_size)); }
constexpr int ncoeff = 7; // young ks_kn phi_deg cohesion eps0 rel_ductility xi
} // namespace

BondCpm::BondCpm(LAMMPS* instance) : Bond(instance) { writedata = 0; }

BondCpm::~BondCpm() {
  if (allocated) memory->destroy(setflag);
}

void BondCpm::allocate() {
  allocated = 1;
  const int n = atom->nbondtypes;
  memory->create(setflag, n + 1, "bond:setflag");
  for (int i = 0; i <= n; ++i) setflag[i] = 0;
  material_.assign(std::size_t(n) + 1, CpmMaterial<double>{});
  law_.assign(std::size_t(n) + 1, std::nullopt);
}

void BondCpm::settings(int narg, char** arg) {
  if (narg != 0 && !(narg == 2 && std::strcmp(arg[0], "omega_threshold") == 0))
    fail_all(error, FLERR, "bond_style icefrac/cpm [omega_threshold W]");
  if (narg == 2) options_.omega_threshold = utils::numeric(FLERR, arg[1], false, lmp);
  if (!(options_.omega_threshold >= 0))
    fail_all(error, FLERR, "bond_style icefrac/cpm: omega_threshold " + std::string(arg[1]) + " outside [0, inf)");
}

void BondCpm::write_restart_settings(FILE* fp) {
  if (comm->me == 0) fwrite(&options_.omega_threshold, sizeof(double), 1, fp);
}

void BondCpm::read_restart_settings(FILE* fp) {
  if (comm->me == 0 && fread(&options_.omega_threshold, sizeof(double), 1, fp) != 1)
    fail_one(error, FLERR, "bond_style icefrac/cpm: truncated restart file");
  MPI_Bcast(&options_.omega_threshold, 1, MPI_DOUBLE, 0, world);
}

void BondCpm::coeff(int narg, char** arg) {
  if (narg != 1 + ncoeff)
    fail_all(error, FLERR, "bond_coeff for icefrac/cpm: N young[Pa] ks_kn[-] friction_angle[deg] cohesion[Pa]|eq10 eps0[-] "
                      "rel_ductility[-] xi[-] (" + std::to_string(narg) + " values given)");
  if (!allocated) allocate();
  int lo, hi;
  utils::bounds(FLERR, arg[0], 1, atom->nbondtypes, lo, hi, error);
  CpmMaterial<double> m;
  m.young = utils::numeric(FLERR, arg[1], false, lmp);
  m.poisson = utils::numeric(FLERR, arg[2], false, lmp);
  m.friction_angle = deg(utils::numeric(FLERR, arg[3], false, lmp));
  // eq10: seed 002 eq 10, c0 = E eps0 tan(phi), as icefrac-cylinder's default
  const bool eq10 = std::strcmp(arg[4], "eq10") == 0;
  m.eps_crack_onset = utils::numeric(FLERR, arg[5], false, lmp);
  m.cohesion = eq10 ? m.young * m.eps_crack_onset * std::tan(m.friction_angle) : utils::numeric(FLERR, arg[4], false, lmp);
  m.rel_ductility = utils::numeric(FLERR, arg[6], false, lmp);
  m.equiv_strain_shear_contrib = utils::numeric(FLERR, arg[7], false, lmp);
  try {
    const auto law = CpmBond<double>::make(m, options_);
    for (int t = lo; t <= hi; ++t) {
      material_[std::size_t(t)] = m;
      law_[std::size_t(t)] = law;
      setflag[t] = 1;
    }
  } catch (const ParameterError& e) {
    fail_all(error, FLERR, std::string("bond_coeff icefrac/cpm: ") + e.what());
  }
}

void BondCpm::init_style() {
  if (force->newton_bond)
    fail_all(error, FLERR, "bond_style icefrac/cpm needs newton_bond off ('newton on off' or 'newton off'): each end keeps "
                      "the bond's state and sums its own forces in slot order, which makes the forces independent "
                      "of the number of ranks");
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    fail_all(error, FLERR, "bond_style icefrac/cpm needs radius, omega and torque (atom_style hybrid sphere bond)");
  if (!comm->ghost_velocity)
    fail_all(error, FLERR, "bond_style icefrac/cpm needs 'comm_modify vel yes' (ghost velocities and spins)");
  const int k = modify->find_fix_by_style("^icefrac/cpm/state$");
  if (k < 0) fail_all(error, FLERR, "bond_style icefrac/cpm needs 'fix ID all icefrac/cpm/state' (the per-bond state)");
  state_ = dynamic_cast<FixCpmState*>(modify->fix[k]);
}

double BondCpm::equilibrium_distance(int) { return 0.0; } // L0 is per bond (its first-step length)

// The atom arrays and constants a sweep reads, loaded once per compute().
struct BondCpm::Frame {
  const tagint* tag;
  double *const *x, *const *v, *const *w;
  const double* radius;
  int* num_bond;
  int** bond_type;
  tagint** bond_atom;
  int nlocal;
  double dt;
  bool energy;
};

// The slot of the bond i-j on local atom j, looked up once and then kept in i's record (slots
// keep their order for the life of a bond, on whichever rank the atoms are).
inline int BondCpm::partner_slot(const Frame& fr, int i, int j, double* rec) {
  const int mj = int(rec[Slot::partner]) - 1; // -1: not looked up yet
  if (unsigned(mj) < unsigned(fr.num_bond[j]) && fr.bond_atom[j][mj] == fr.tag[i]) [[likely]]
    return mj;
  return find_partner_slot(fr, i, j, rec);
}

int BondCpm::find_partner_slot(const Frame& fr, int i, int j, double* rec) {
  int mj = 0;
  while (mj < fr.num_bond[j] && fr.bond_atom[j][mj] != fr.tag[i]) ++mj;
  if (mj == fr.num_bond[j]) fail_one(error, FLERR, "bond_style icefrac/cpm needs both ends to list the bond (newton_bond off)");
  rec[Slot::partner] = mj + 1;
  return mj;
}

// One step of the bond between slot m of local atom i and its partner j (local or ghost), in the
// tag order of its ends (a = lower tag), from exact copies of both spheres, so that the ranks
// holding either end compute the same bits. Writes i's record and, when j is local, j's.
// Returns whether the bond broke (its slots now carry type 0).
template <bool Energy> [[gnu::always_inline]] inline bool BondCpm::advance(const Frame& fr, int i, int m, int j, double* rec) {
  const bool i_low = fr.tag[i] < fr.tag[j];
  const int a = i_low ? i : j, b = i_low ? j : i;
  // geometry of icefrac-cylinder, in its operations (examples/scene/interactions.hpp, sphere_contact)
  const V3 xa = load(fr.x[a]), wa = load(fr.w[a]), wb = load(fr.w[b]);
  const V3 d = load(fr.x[b]) - xa;
  const double dist = d.norm();
  const double inverse = 1 / dist;
  const V3 n = d * inverse;
  const double ra = fr.radius[a], rb = fr.radius[b];
  const double half = (ra + rb - dist) / 2; // half the penetration
  const V3 rel = (load(fr.v[b]) - load(fr.v[a])) * ((ra + rb) * inverse) - wb.cross(rb * n) - wa.cross(ra * n);
  const V3 shear_increment = (rel - n.dot(rel) * n) * fr.dt;
  if (rec[Slot::length] == 0) { // the bond's first step: L0 = this distance, a virgin state
    std::fill_n(rec, Slot::bond_values, 0.0);
    rec[Slot::length] = dist;
  }
  // carry the shear strain into this step's plane (normal rotation, then mean twist), add the increment
  const double inv_length = 1 / rec[Slot::length];
  const V3 eps_t = carry_shear_strain(load(rec + Slot::eps_t), load(rec + Slot::normal), n, 0.5 * fr.dt * n.dot(wa + wb),
                                      V3(shear_increment * inv_length));
  const double eps_n = (dist - rec[Slot::length]) * inv_length;
  store(rec + Slot::normal, n);
  const CpmBond<double>& law = *law_[std::size_t(fr.bond_type[i][m])];
  const CpmResult<double> r = law.update(unpack_state(rec), eps_n, eps_t);
  V3 f = V3::Zero();
  double e_bond = 0;
  const bool broken = r.status == Status::ok && r.broken;
  if (r.status == Status::ok && !broken) {
    pack_state(rec, r.state);
    store(rec + Slot::eps_t, eps_t);
    const double rmin = std::min(ra, rb);
    const double area = std::numbers::pi * rmin * rmin;
    f = area * (r.sigma_n * n + r.sigma_t); // on a, at the contact point
    if (Energy && fr.energy) e_bond = law.elastic_energy_density(r, eps_n) * area * rec[Slot::length];
  } else if (broken) {
    rec[Slot::omega] = 1; // the record says why the slot carries type 0
    fr.bond_type[i][m] = 0;
  }
  // the arms from the centres to the contact point lie along n: torque = arm (n x F) on both
  const V3 c = n.cross(f);
  const V3 ta = (ra - half) * c, tb = (rb - half) * c;
  store(rec + Slot::force, i_low ? f : V3(-f));
  store(rec + Slot::torque, i_low ? ta : tb);
  rec[Slot::energy] = e_bond;
  if (j >= fr.nlocal) return broken;
  // the other end's copy, on this rank
  const int mj = partner_slot(fr, i, j, rec);
  double* other = state_->slot(j, mj);
  std::memcpy(other, rec, sizeof(double) * Slot::bond_values);
  store(other + Slot::force, i_low ? V3(-f) : f);
  store(other + Slot::torque, i_low ? tb : ta);
  other[Slot::energy] = e_bond;
  if (broken) fr.bond_type[j][mj] = 0;
  return broken;
}

// Half the bond's virial and energy for the local end i: summed over both ends (on one rank or
// two), W = sym((x_i - x_j) (x) F_i), the full non-central virial. Symmetrised: the bond's couple
// is balanced by the torques on its two spheres.
void BondCpm::tally(int i, int j, const double* rec) {
  double** x = atom->x;
  const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
  const double* f = rec + Slot::force;
  const double vir[6] = {0.5 * dx * f[0],
                         0.5 * dy * f[1],
                         0.5 * dz * f[2],
                         0.25 * (dx * f[1] + dy * f[0]),
                         0.25 * (dx * f[2] + dz * f[0]),
                         0.25 * (dy * f[2] + dz * f[1])};
  if (eflag_global) energy += 0.5 * rec[Slot::energy];
  if (eflag_atom) eatom[i] += 0.5 * rec[Slot::energy];
  for (int k = 0; k < 6; ++k) {
    if (vflag_global) virial[k] += vir[k];
    if (vflag_atom) vatom[i][k] += vir[k];
  }
}

// One pass over the atoms. A bond is advanced at the first visit to one of its local ends (both
// records written), so a slot whose partner is a local atom already passed holds this step's
// record. Each atom adds its own slots in slot order: the same sum on any number of ranks.
// Fresh: advance the bonds (else replay the records); Tally: energy and virial; Periodic: take
// the partner's image closest to i.
template <bool Fresh, bool Tally, bool Periodic> [[gnu::flatten]] void BondCpm::sweep(const Frame& fr) {
  double **f = atom->f, **torque = atom->torque;
  for (int i = 0; i < fr.nlocal; ++i) {
    V3 fi = load(f[i]), ti = load(torque[i]);
    const int* type = fr.bond_type[i];
    const tagint* partner = fr.bond_atom[i];
    const int slots = fr.num_bond[i];
    for (int m = 0; m < slots; ++m) {
      if (type[m] <= 0) continue;
      double* rec = state_->slot(i, m);
      int j = -1;
      if constexpr (Fresh || Tally) {
        j = atom->map(partner[m]);
        if (j < 0) fail_one(error, FLERR, "bond_style icefrac/cpm: a bond partner is missing (increase comm_modify cutoff)");
        if constexpr (Periodic) j = domain->closest_image(i, j); // without periodic images the map's atom is the only copy
      }
      if constexpr (Fresh)
        if (j > i && advance<Tally>(fr, i, m, j, rec)) continue; // broke now: no force
      fi += load(rec + Slot::force);
      ti += load(rec + Slot::torque);
      if constexpr (Tally) tally(i, j, rec);
    }
    store(f[i], fi);
    store(torque[i], ti);
  }
}

void BondCpm::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  const Frame fr{atom->tag,       atom->x,         atom->v,      atom->omega, atom->radius, atom->num_bond,
                 atom->bond_type, atom->bond_atom, atom->nlocal, update->dt,  eflag_either != 0};
  // every bond advances once per step; a second call at the same step (setup after a run, after
  // read_restart) adds the stored forces again
  const bool fresh = state_->last_step != update->ntimestep;
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;
  if (periodic) {
    if (fresh) evflag ? sweep<true, true, true>(fr) : sweep<true, false, true>(fr);
    else evflag ? sweep<false, true, true>(fr) : sweep<false, false, true>(fr);
  } else {
    if (fresh) evflag ? sweep<true, true, false>(fr) : sweep<true, false, false>(fr);
    else evflag ? sweep<false, true, false>(fr) : sweep<false, false, false>(fr);
  }
  state_->last_step = update->ntimestep;
}

// The normal force of the bond i-j at distance sqrt(rsq) with its stored damage and no shear
// (compute bond/local); returns the elastic energy. fforce: LAMMPS' F_i = fforce (x_i - x_j).
double BondCpm::single(int type, double rsq, int i, int j, double& fforce) {
  fforce = 0;
  if (!state_ || type <= 0 || !law_[std::size_t(type)]) return 0;
  int m = 0;
  while (m < atom->num_bond[i] && atom->bond_atom[i][m] != atom->tag[j]) ++m;
  if (m == atom->num_bond[i]) return 0;
  const double* rec = state_->slot(i, m);
  if (rec[Slot::length] == 0) return 0;
  const double dist = std::sqrt(rsq), rmin = std::min(atom->radius[i], atom->radius[j]);
  const double eps_n = (dist - rec[Slot::length]) / rec[Slot::length];
  const auto r = law_[std::size_t(type)]->update(unpack_state(rec), eps_n, V3::Zero());
  const double area = std::numbers::pi * rmin * rmin;
  fforce = -area * r.sigma_n / dist;
  return law_[std::size_t(type)]->elastic_energy_density(r, eps_n) * area * rec[Slot::length];
}

// LAMMPS' read_restart calls only read_restart(): the settings travel in front of the coefficients
void BondCpm::write_restart(FILE* fp) {
  write_restart_settings(fp);
  if (comm->me != 0) return;
  for (int t = 1; t <= atom->nbondtypes; ++t) {
    const CpmMaterial<double>& m = material_[std::size_t(t)];
    const double c[ncoeff] = {m.young, m.poisson, m.friction_angle, m.cohesion, m.eps_crack_onset, m.rel_ductility,
                              m.equiv_strain_shear_contrib};
    fwrite(c, sizeof(double), ncoeff, fp);
  }
}

void BondCpm::read_restart(FILE* fp) {
  read_restart_settings(fp);
  allocate();
  const int n = atom->nbondtypes;
  std::vector<double> c(std::size_t(n) * ncoeff);
  if (comm->me == 0 && fread(c.data(), sizeof(double), c.size(), fp) != c.size())
    fail_one(error, FLERR, "bond_style icefrac/cpm: truncated restart file");
  MPI_Bcast(c.data(), int(c.size()), MPI_DOUBLE, 0, world);
  for (int t = 1; t <= n; ++t) {
    const double* p = &c[std::size_t(t - 1) * ncoeff];
    CpmMaterial<double> m;
    m.young = p[0], m.poisson = p[1], m.friction_angle = p[2], m.cohesion = p[3];
    m.eps_crack_onset = p[4], m.rel_ductility = p[5], m.equiv_strain_shear_contrib = p[6];
    material_[std::size_t(t)] = m;
    law_[std::size_t(t)] = CpmBond<double>::make(m, options_);
    setflag[t] = 1;
  }
}

Bond* make_bond_cpm(LAMMPS* lmp) { return new BondCpm(lmp); }

} // namespace icefrac::lammps
