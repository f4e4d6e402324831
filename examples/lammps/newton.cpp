// fix ID group icefrac/newton damping D [blockz GROUP]
// icefrac-cylinder's integrator (examples/scene/integrator.hpp): leapfrog for translation and
// rotation of spheres (I = 2/5 m r^2) with Cundall's non-viscous damping, each acceleration
// component scaled by 1 - D sign(a_k (v_k + a_k dt/2)). Atoms of GROUP keep their z velocity
// (Yade's UniaxialStrainer blocks the axial degree of freedom of the end particles).
// It runs in initial_integrate on the forces of the previous force call, so LAMMPS' setup force
// call is the driver's first step and LAMMPS' step n its step n + 1 (same positions and velocities).
#include "lammps.hpp"

#include <string>

using namespace LAMMPS_NS;

namespace icefrac::lammps {
namespace {

double sign(double v) { return double((v > 0) - (v < 0)); }

class FixNewton : public Fix {
public:
  FixNewton(LAMMPS* instance, int narg, char** arg) : Fix(instance, narg, arg) {
    if (narg != 5 && narg != 7) fail_all(error, FLERR, "fix icefrac/newton: fix ID group icefrac/newton damping D [blockz GROUP]");
    if (std::string(arg[3]) != "damping") fail_all(error, FLERR, std::string("fix icefrac/newton: expected 'damping', got '") + arg[3] + "'");
    damping_ = utils::numeric(FLERR, arg[4], false, instance);
    if (!(damping_ >= 0 && damping_ < 1))
      fail_all(error, FLERR, "fix icefrac/newton: damping " + std::string(arg[4]) + " outside [0, 1)");
    if (narg == 7) {
      if (std::string(arg[5]) != "blockz") fail_all(error, FLERR, std::string("fix icefrac/newton: expected 'blockz', got '") + arg[5] + "'");
      const int g = group->find(arg[6]);
      if (g < 0) fail_all(error, FLERR, std::string("fix icefrac/newton: no group '") + arg[6] + "'");
      blocked_bit_ = group->bitmask[g];
    }
    if (!atom->rmass_flag || !atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
      fail_all(error, FLERR, "fix icefrac/newton needs atom_style sphere (radius, rmass, omega, torque)");
    time_integrate = 1;
  }
  int setmask() override { return FixConst::INITIAL_INTEGRATE; }
  void initial_integrate(int) override {
    double **x = atom->x, **v = atom->v, **f = atom->f, **w = atom->omega, **t = atom->torque;
    const double *m = atom->rmass, *r = atom->radius;
    const int* mask = atom->mask;
    const double dt = update->dt;
    for (int i = 0; i < atom->nlocal; ++i) {
      if (!(mask[i] & groupbit)) continue;
      const bool blocked = mask[i] & blocked_bit_;
      const double inertia = 2.0 / 5.0 * m[i] * r[i] * r[i];
      for (int k = 0; k < 3; ++k) {
        double a = f[i][k] / m[i];
        if (damping_ > 0) a *= 1 - damping_ * sign(a * (v[i][k] + 0.5 * dt * a));
        if (!(blocked && k == 2)) v[i][k] += dt * a;
      }
      for (int k = 0; k < 3; ++k) {
        double alpha = t[i][k] / inertia;
        if (damping_ > 0) alpha *= 1 - damping_ * sign(alpha * (w[i][k] + 0.5 * dt * alpha));
        w[i][k] += dt * alpha;
      }
      for (int k = 0; k < 3; ++k) x[i][k] += dt * v[i][k];
    }
  }

private:
  double damping_ = 0;
  int blocked_bit_ = 0;
};

// fix ID all icefrac/peak v_VALUE v_AT [every N]: the largest VALUE over the steps it samples,
// AT at that step, the step. The variables are evaluated on every step by default, as
// icefrac-cylinder takes its peak; every N samples each N-th step (and the setup), which saves the
// collectives the variables need on the other steps (a peak resolved to N steps).
class FixPeak : public Fix {
public:
  FixPeak(LAMMPS* instance, int narg, char** arg) : Fix(instance, narg, arg) {
    if (narg != 5 && narg != 7) fail_all(error, FLERR, "fix icefrac/peak: fix ID group icefrac/peak v_VALUE v_AT [every N]");
    for (int k = 0; k < 2; ++k) {
      const std::string a = arg[3 + k];
      if (a.rfind("v_", 0) != 0) fail_all(error, FLERR, "fix icefrac/peak: expected a v_name, got '" + a + "'");
      names_[k] = a.substr(2);
    }
    nevery = 1;
    if (narg == 7) {
      if (std::string(arg[5]) != "every") fail_all(error, FLERR, std::string("fix icefrac/peak: expected 'every', got '") + arg[5] + "'");
      nevery = utils::inumeric(FLERR, arg[6], false, instance);
      if (nevery < 1) fail_all(error, FLERR, "fix icefrac/peak: every " + std::string(arg[6]) + " is not a step count >= 1");
    }
    vector_flag = 1;
    size_vector = 3;
    global_freq = 1;
    extvector = 0;
    restart_global = 1;
  }
  int setmask() override { return FixConst::END_OF_STEP; }
  void init() override {
    for (int k = 0; k < 2; ++k) {
      ivar_[k] = input->variable->find(names_[k].c_str());
      if (ivar_[k] < 0) fail_all(error, FLERR, "fix icefrac/peak: no variable '" + names_[k] + "'");
      if (!input->variable->equalstyle(ivar_[k])) fail_all(error, FLERR, "fix icefrac/peak: variable '" + names_[k] + "' is not equal-style");
    }
  }
  void setup(int) override { end_of_step(); }
  void end_of_step() override {
    modify->clearstep_compute();
    const double value = input->variable->compute_equal(ivar_[0]);
    const double at = input->variable->compute_equal(ivar_[1]);
    modify->addstep_compute((update->ntimestep / nevery + 1) * nevery);
    if (!seen_ || value > peak_[0]) {
      seen_ = true;
      peak_[0] = value;
      peak_[1] = at;
      peak_[2] = double(update->ntimestep);
    }
  }
  double compute_vector(int k) override { return peak_[k]; }
  void write_restart(FILE* fp) override {
    if (comm->me != 0) return;
    const double list[4] = {double(seen_), peak_[0], peak_[1], peak_[2]};
    const int size = sizeof(list);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 4, fp);
  }
  void restart(char* buf) override {
    const double* list = reinterpret_cast<double*>(buf);
    seen_ = list[0] != 0;
    for (int k = 0; k < 3; ++k) peak_[k] = list[1 + k];
  }

private:
  std::string names_[2];
  int ivar_[2] = {-1, -1};
  bool seen_ = false;
  double peak_[3] = {0, 0, 0};
};

} // namespace

Fix* make_fix_newton(LAMMPS* lmp, int narg, char** arg) { return new FixNewton(lmp, narg, arg); }
Fix* make_fix_peak(LAMMPS* lmp, int narg, char** arg) { return new FixPeak(lmp, narg, arg); }

} // namespace icefrac::lammps
