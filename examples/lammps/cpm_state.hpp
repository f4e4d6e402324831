#pragma once
// fix icefrac/cpm/state: the per-bond state of bond style icefrac/cpm, stored on the atoms so that
// it migrates, is exchanged and is restarted with them. Each owned atom holds one record of
// Slot::size doubles per bond slot m of atom->bond_atom[i] (bond_per_atom slots). With
// newton_bond off both atoms of a bond list it, and both records are kept bit-identical (every
// update is computed in the bond's tag order from ghost copies that are exact).
//   fix ID all icefrac/cpm/state        (after read_data / read_restart, before the first run)
#include "lammps.hpp"

#include <cstddef>

namespace icefrac::lammps {

/// Layout of one slot's record (doubles).
struct Slot {
  // 0-5: CpmState packed by icefrac/adapters/pack.hpp (kappa, omega, eps_n_pl, eps_t_pl x 3)
  static constexpr int omega = 1;
  static constexpr int eps_t = 6;  // total shear strain, carried into each step's contact plane (3)
  static constexpr int normal = 9; // last step's unit normal, from the lower tag to the higher (3)
  static constexpr int length = 12; // L0 [m], the distance at the bond's first step; 0 = not yet set
  static constexpr int force = 13;  // force on THIS atom at the last computed step [N] (3)
  static constexpr int torque = 16; // torque on THIS atom [N m] (3)
  static constexpr int energy = 19; // elastic energy of the bond [J]
  static constexpr int partner = 20; // 1 + the bond's slot on the other atom (0: not looked up yet)
  static constexpr int size = 21;
  static constexpr int bond_values = 13; // [0, length]: what both ends share
};

class FixCpmState : public LAMMPS_NS::Fix {
public:
  FixCpmState(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  ~FixCpmState() override;
  int setmask() override { return 0; }
  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double* buf) override;
  int unpack_exchange(int nlocal, double* buf) override;
  int pack_restart(int i, double* buf) override;
  void unpack_restart(int nlocal, int nth) override;
  int maxsize_restart() override { return per_atom() + 1; }
  int size_restart(int) override { return per_atom() + 1; }
  void write_restart(FILE* fp) override;
  void restart(char* buf) override;
  double memory_usage() override;

  double* slot(int i, int m) noexcept { return values_[i] + std::ptrdiff_t(m) * Slot::size; }
  int slots() const noexcept { return slots_; }
  /// Timestep whose forces the records hold (-1: none). A second force call at the same step
  /// (the setup of a run that follows a run, or of a run after read_restart) replays them.
  LAMMPS_NS::bigint last_step = -1;

private:
  int per_atom() const noexcept { return slots_ * Slot::size; }
  int slots_ = 0;
  double** values_ = nullptr;
};

LAMMPS_NS::Fix* make_cpm_state(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);

} // namespace icefrac::lammps
