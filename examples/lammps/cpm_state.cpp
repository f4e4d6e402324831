#include "cpm_state.hpp"

#include <algorithm>
#include <cstring>

using namespace LAMMPS_NS;

namespace icefrac::lammps {

FixCpmState::FixCpmState(LAMMPS* instance, int narg, char** arg) : Fix(instance, narg, arg) {
  if (narg != 3) fail_all(error, FLERR, "fix icefrac/cpm/state takes no arguments: fix ID all icefrac/cpm/state");
  if (igroup != 0) fail_all(error, FLERR, "fix icefrac/cpm/state must be defined for group all");
  if (!atom->molecular || atom->bond_per_atom <= 0)
    fail_all(error, FLERR, "fix icefrac/cpm/state needs bonds (atom_style hybrid sphere bond, read_data first)");
  slots_ = atom->bond_per_atom;
  restart_peratom = 1; // per-atom records go into restart files
  restart_global = 1;  // so does last_step
  create_attribute = 1;
  maxexchange = per_atom();
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; ++i) set_arrays(i);
}

FixCpmState::~FixCpmState() {
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(values_);
}

void FixCpmState::grow_arrays(int nmax) { memory->grow(values_, nmax, per_atom(), "icefrac/cpm/state:values"); }

void FixCpmState::copy_arrays(int i, int j, int) {
  std::memcpy(values_[j], values_[i], sizeof(double) * std::size_t(per_atom()));
}

void FixCpmState::set_arrays(int i) { std::fill_n(values_[i], per_atom(), 0.0); }

int FixCpmState::pack_exchange(int i, double* buf) {
  std::memcpy(buf, values_[i], sizeof(double) * std::size_t(per_atom()));
  return per_atom();
}

int FixCpmState::unpack_exchange(int nlocal, double* buf) {
  std::memcpy(values_[nlocal], buf, sizeof(double) * std::size_t(per_atom()));
  return per_atom();
}

// restart records: the count (this record's length, LAMMPS' convention) then the values
int FixCpmState::pack_restart(int i, double* buf) {
  buf[0] = per_atom() + 1;
  std::memcpy(buf + 1, values_[i], sizeof(double) * std::size_t(per_atom()));
  return per_atom() + 1;
}

void FixCpmState::unpack_restart(int nlocal, int nth) {
  double** extra = atom->extra;
  int m = 0; // skip the records of the fixes before this one
  for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[nlocal][m]);
  if (static_cast<int>(extra[nlocal][m]) != per_atom() + 1)
    fail_one(error, FLERR, "fix icefrac/cpm/state: the restart file holds another number of bond slots per atom or another record size");
  std::memcpy(values_[nlocal], &extra[nlocal][m + 1], sizeof(double) * std::size_t(per_atom()));
}

void FixCpmState::write_restart(FILE* fp) {
  if (comm->me != 0) return;
  const double list[1] = {double(last_step)};
  const int size = sizeof(list);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 1, fp);
}

void FixCpmState::restart(char* buf) { last_step = static_cast<bigint>(reinterpret_cast<double*>(buf)[0]); }

double FixCpmState::memory_usage() { return double(atom->nmax) * per_atom() * sizeof(double); }

Fix* make_cpm_state(LAMMPS* lmp, int narg, char** arg) { return new FixCpmState(lmp, narg, arg); }

} // namespace icefrac::lammps
