#pragma once
// bond_style icefrac/cpm: Yade's CPM bond law (include/icefrac/bond/cpm.hpp) on every bond, with
// the contact geometry of icefrac-cylinder (Yade's ScGeom: the shear strain carried into each
// step's contact plane, plus the increment from the relative velocity at the contact point).
//   newton on off                 (required: newton_bond off; see README "Why newton_bond off")
//   bond_style icefrac/cpm [omega_threshold W]   (Yade's Law2.omegaThreshold, default 1)
//   bond_coeff N young ks_kn phi_deg cohesion|eq10 eps0 rel_ductility xi   (cohesion: Yade sigmaT)
//   fix state all icefrac/cpm/state
// A bond the law breaks gets bond type 0 (kept in its slot, never computed again): Yade deletes it.
#include "cpm_state.hpp"

#include <icefrac/bond/cpm.hpp>

#include <optional>
#include <vector>

#include <bond.h>

namespace icefrac::lammps {

class BondCpm : public LAMMPS_NS::Bond {
public:
  explicit BondCpm(LAMMPS_NS::LAMMPS* lmp);
  ~BondCpm() override;
  void compute(int eflag, int vflag) override;
  void settings(int narg, char** arg) override;
  void coeff(int narg, char** arg) override;
  void write_restart_settings(FILE* fp) override;
  void read_restart_settings(FILE* fp) override;
  void init_style() override;
  double equilibrium_distance(int) override;
  void write_restart(FILE* fp) override;
  void read_restart(FILE* fp) override;
  double single(int type, double rsq, int i, int j, double& fforce) override;

private:
  void allocate();
  struct Frame;
  template <bool Fresh, bool Tally, bool Periodic> void sweep(const Frame& fr);
  /// One step of the bond in slot m of local atom i, whose partner is j; rec is i's record.
  template <bool Energy> bool advance(const Frame& fr, int i, int m, int j, double* rec);
  int partner_slot(const Frame& fr, int i, int j, double* rec);
  [[gnu::noinline, gnu::cold]] int find_partner_slot(const Frame& fr, int i, int j, double* rec);
  void tally(int i, int j, const double* rec);

  CpmLawOptions<double> options_{};
  std::vector<CpmMaterial<double>> material_; // per type (index 0 unused)
  std::vector<std::optional<CpmBond<double>>> law_;
  FixCpmState* state_ = nullptr;
};

LAMMPS_NS::Bond* make_bond_cpm(LAMMPS_NS::LAMMPS* lmp);

} // namespace icefrac::lammps
