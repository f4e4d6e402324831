// icefrac-point-check: holds one figure of an icefrac-point summary.json against the closed form
// its path file was written for (README.md here, "The path files here"). The material and the
// stages are read from the summary's copy of the input, so no number is repeated here.
//   icefrac-point-check <summary.json> <form>
// form: cutoff_plateau, uniaxial_plateau, confined_strength, triaxial_strength, relaxation,
// shear_plateau; checks (the path file's own checks all passed); or dissipation (history.csv beside the summary: its dissipation column against
// the stress and plastic-strain columns). Exit 0 and one line when the figure matches; 1 and the
// numbers otherwise.
//
// Perzyna with Phi = F and an associated potential (psi = phi): eps_p_dot = gamma F dF/dsigma.
// At a constant strain rate R the stress becomes stationary (the transient decays by
// 1/(1 + E gamma dt) per backward Euler step), so all of the rate is plastic and
// gamma F dF/dsigma = R fixes the overstress F; backward Euler's fixed point is the ODE's own,
// so the plateau is exact to rounding. The tolerance of the exact forms, 1e-9 relative, lies
// far above the driver's and the return map's rounding (256 eps of the stress scale) and far
// below the overstress each form predicts (checked: at most a hundredth of it).
#include "path_file.hpp"

#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <functional>

using namespace icefrac::point;
using nlohmann::json;

namespace {

constexpr double exact_rel = 1e-9;

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const json& at(const json& j, const std::string& key) {
  if (!j.contains(key)) throw Failure("summary.json has no \"" + key + "\"");
  return j.at(key);
}

/// The total zz strain at the end of stage k: its strain target, or the elastic strain of its
/// stress targets (a stage driven to a stress on all three normals).
double eps_zz_end(const json& stages, std::size_t k, const MaterialSpec& m) {
  if (k == std::size_t(-1)) return 0; // before the first stage (these files have no initial stress)
  const json& s = stages.at(k);
  if (s.contains("strain") && s["strain"].contains("zz")) return s["strain"]["zz"].get<double>();
  if (s.contains("stress")) {
    const json& t = s["stress"];
    if (t.contains("xx") && t.contains("yy") && t.contains("zz"))
      return (t["zz"].get<double>() - m.poisson * (t["xx"].get<double>() + t["yy"].get<double>())) / m.young;
  }
  throw Failure("stage " + std::to_string(k) + " sets neither the zz strain nor all three normal stresses");
}

/// |d eps / dt| of component `c` in stage k, strain-controlled from the previous stage's value.
double strain_rate(const json& stages, std::size_t k, const std::string& c, const MaterialSpec& m) {
  const json& s = stages.at(k);
  const double t1 = s["end_time"].get<double>(), t0 = k ? stages.at(k - 1)["end_time"].get<double>() : 0.0;
  double e1 = s.at("strain").at(c).get<double>(), e0 = 0;
  if (c == "zz") e0 = eps_zz_end(stages, k - 1, m);
  else if (k) e0 = stages.at(k - 1).at("strain").at(c).get<double>();
  return std::abs(e1 - e0) / (t1 - t0);
}

/// The Lode factor K at theta = +30 deg (triaxial compression): Mohr-Coulomb's
/// cos(theta) - sin(theta) sin(phi)/sqrt(3), or the Abbo-Sloan C2 rounding K = A + B x + C x^2,
/// x = sin(3 theta), whose value, slope and curvature meet Mohr-Coulomb's at theta_T.
double lode_factor_30(const MaterialSpec& m) {
  const double s = std::sin(icefrac::deg(m.phi_deg));
  const auto mc = [&](double t) { return std::cos(t) - std::sin(t) * s / std::sqrt(3.0); };
  if (!m.rounded) return mc(icefrac::deg(30.0));
  const double t = icefrac::deg(m.transition_deg), c3 = std::cos(3 * t), x = std::sin(3 * t);
  const double k = mc(t), k1 = -std::sin(t) - std::cos(t) * s / std::sqrt(3.0), k2 = -k;
  // dK/dtheta = 3 cos(3t) (B + 2 C x), d2K/dtheta2 = 18 cos^2(3t) C - 9 x (B + 2 C x)
  const double C = (k2 + 3 * x * k1 / c3) / (18 * c3 * c3), B = k1 / (3 * c3) - 2 * C * x, A = k - B * x - C * x * x;
  return A + B + C;
}

/// F and dF/dsigma_zz on the compression axis: sigma = diag(l, l, z), z < l (theta = +30 deg),
/// F = p sin(phi) + sqrt(J2 K^2 + b^2) - c cos(phi), b = a sin(phi) for the hyperbolic apex.
/// dK/dtheta = 0 there (a smooth rounding's extreme; the sharp edge's two planes share their zz
/// slope), so dF/dz has no Lode term.
struct Axial {
  double sin_phi, cos_phi, c, K, b;
  explicit Axial(const MaterialSpec& m)
      : sin_phi(std::sin(icefrac::deg(m.phi_deg))), cos_phi(std::cos(icefrac::deg(m.phi_deg))), c(m.cohesion),
        K(lode_factor_30(m)), b(m.rounded ? m.apex * sin_phi : 0.0) {}
  double F(double l, double z) const {
    const double J2 = (l - z) * (l - z) / 3;
    return (2 * l + z) / 3 * sin_phi + std::sqrt(J2 * K * K + b * b) - c * cos_phi;
  }
  double dF_dz(double l, double z) const {
    const double J2 = (l - z) * (l - z) / 3;
    return sin_phi / 3 - K * K * (l - z) / 3 / std::sqrt(J2 * K * K + b * b);
  }
  /// The z below hi where g(z) = 0, g(hi) < 0 and g increasing as z falls (bisection to the last bit).
  double solve(double hi, const std::function<double(double)>& g) const {
    const double l = hi;
    double lo = l - c;
    while (g(lo) < 0) lo = l - 2 * (l - lo);
    for (int k = 0; k < 200 && hi - lo > 0; ++k) {
      const double mid = 0.5 * (lo + hi);
      if (mid == lo || mid == hi) break;
      (g(mid) < 0 ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

int report(const std::string& form, const std::string& what, double got, double expected, double tol) {
  const double d = std::abs(got - expected);
  const bool ok = d <= tol;
  std::printf("%s: %s %s %.12g, closed form %.12g, |difference| %.3g %s tolerance %.3g\n", form.c_str(), ok ? "" : "FAIL:",
              what.c_str(), got, expected, d, ok ? "<=" : ">", tol);
  return ok ? 0 : 1;
}

/// The exact forms must resolve what they predict: tolerance at most a hundredth of it.
void resolves(double overstress, double tol) {
  if (!(tol <= 0.01 * std::abs(overstress)))
    throw Failure("the tolerance " + std::to_string(tol) + " cannot resolve the overstress " + std::to_string(overstress));
}

/// history.csv as columns of numbers (the status column is left out).
std::map<std::string, std::vector<double>> read_history(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Failure("cannot read " + file.string());
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream ss(line); std::getline(ss, cell, ',');) names.push_back(cell);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    for (std::size_t k = 0; k < names.size() && std::getline(ss, cell, ','); ++k)
      if (names[k] != "status") cols[names[k]].push_back(std::stod(cell));
  }
  return cols;
}

/// The dissipation column against the trapezoid (sigma_n + sigma_n+1)/2 : (eps_p,n+1 - eps_p,n)
/// recomputed from the stress and plastic-strain columns (tensor components: the shears count
/// twice), step by step, and each increment non-negative. Associated perfect plasticity with the
/// origin inside the convex surface dissipates: n : sigma >= F(sigma) - F(0) > 0 for the normal n
/// at a stress on or outside the surface, and both ends of a plastic step lie there. Tolerance:
/// the stresses are printed to 10 digits (relative rounding 5e-10, so 1e-9 of sum |sigma_i
/// d eps_p,i|), the plastic strains and the dissipation to 17 (their round trip; 4 eps of D).
int check_dissipation(const std::filesystem::path& summary) {
  const auto h = read_history(summary.parent_path() / "history.csv");
  const char* comp[6] = {"xx", "yy", "zz", "yz", "zx", "xy"};
  const auto& D = h.at("dissipation_j_m3");
  double worst = 0, worst_ratio = 0, least = 0;
  std::size_t worst_row = 0;
  for (std::size_t n = 1; n < D.size(); ++n) {
    double inc = 0, scale = 0;
    for (int i = 0; i < 6; ++i) {
      const std::string c = comp[i];
      const double w = i < 3 ? 1 : 2;
      const double sbar = 0.5 * (h.at("sigma_" + c + "_pa")[n - 1] + h.at("sigma_" + c + "_pa")[n]);
      const double dep = h.at("eps_p_" + c)[n] - h.at("eps_p_" + c)[n - 1];
      inc += w * sbar * dep;
      scale += w * std::abs(sbar * dep);
    }
    const double tol = 1e-9 * scale + 4 * std::numeric_limits<double>::epsilon() * std::abs(D[n]);
    const double diff = std::abs((D[n] - D[n - 1]) - inc);
    const double ratio = diff == 0 ? 0 : diff / tol; // (tol 0: an elastic step, where any difference fails)
    if (ratio > worst_ratio) worst_ratio = ratio, worst = diff, worst_row = n;
    least = std::min(least, (D[n] - D[n - 1]) + tol);
  }
  std::printf("dissipation: D = %.12g J/m^3 at the end; worst |dD - sigma_bar : d eps_p| %.3g J/m^3 at step %zu, %.3g of its "
              "tolerance\n", D.back(), worst, worst_row, worst_ratio);
  if (worst_ratio > 1) return std::printf("dissipation: FAIL: the increments do not match the columns\n"), 1;
  if (least < 0) return std::printf("dissipation: FAIL: a negative increment\n"), 1;
  return 0;
}

int check(const json& j, const std::string& form) {
  if (form == "checks") { // the file's own checks, each against its closed form, all passed
    const json& c = at(j, "checks");
    if (c.empty()) throw Failure("the path file has no checks");
    int failed = 0;
    for (const auto& r : c) {
      std::printf("checks: %s %s: %s\n", r.at("check").get<std::string>().c_str(), r.at("passed").get<bool>() ? "passed" : "FAIL",
                  r.contains("worst") ? r.at("worst").dump().c_str() : r.value("note", "").c_str());
      failed += !r.at("passed").get<bool>();
    }
    return failed ? 1 : 0;
  }
  if (at(j, "status").get<std::string>() != "ok" || at(j, "steps_done") != at(j, "steps_total"))
    throw Failure("the run did not reach its end: " + at(j, "message").dump());
  const json& input = at(j, "input");
  const MaterialSpec m = material_spec(at(input, "material"));
  const json& stages = at(input, "stages");
  const json& fin = at(j, "final");
  if (m.model != "mohr_coulomb" || m.psi_deg != m.phi_deg) throw Failure("the closed forms are for associated Mohr-Coulomb");
  if (m.hardening) throw Failure("the closed forms are for a fixed cohesion (a hardening file holds its own softening check)");
  if (m.rate_independent || m.power_law || m.explicit_euler)
    throw Failure("the closed forms are for Perzyna flow with Phi = F by the implicit return");
  if (input.contains("initial_stress")) throw Failure("the closed forms start from zero stress");
  const double gamma = m.gamma; // [1/(Pa s)]
  const Axial ax(m);
  const std::size_t last = stages.size() - 1;

  if (form == "cutoff_plateau") {
    // uniaxial tension: Rankine F = sigma_zz - sigma_T, dF/dsigma_zz = 1, so gamma F = R
    if (!m.sigma_T) throw Failure("no tension cut-off");
    const double R = strain_rate(stages, last, "zz", m), plateau = *m.sigma_T + R / gamma;
    // the cut-off governs: Mohr-Coulomb alone caps uniaxial tension at 2 c cos(phi)/(1 + sin(phi))
    if (!(plateau < 2 * m.cohesion * ax.cos_phi / (1 + ax.sin_phi))) throw Failure("Mohr-Coulomb caps the tension first");
    const double tol = exact_rel * plateau;
    resolves(R / gamma, tol);
    return report(form, "final sigma_zz", fin["sigma_zz_pa"].get<double>(), plateau, tol);
  }
  if (form == "uniaxial_plateau") {
    // uniaxial compression, lateral stress free: gamma F (-dF/dz) = R on the compression axis
    const double R = strain_rate(stages, last, "zz", m);
    const double z0 = ax.solve(0, [&](double s) { return ax.F(0, s); }); // rate-independent: F = 0
    const double z = ax.solve(z0, [&](double s) { return ax.F(0, s) * -ax.dF_dz(0, s) - R / gamma; });
    const double tol = exact_rel * std::abs(z);
    resolves(z - z0, tol);
    return report(form, "final sigma_zz", fin["sigma_zz_pa"].get<double>(), z, tol);
  }
  if (form == "confined_strength" || form == "triaxial_strength") {
    // the axial strength z* at the final lateral stress l: F(l, z*) = 0. The stress is not
    // stationary here, but the plastic zz rate is at most R (the elastic zz rate has the sign of
    // the total: along the surface d sigma_zz / d sigma_lateral > 2 nu), so F <= R/(gamma |dF/dz|),
    // and F convex gives 0 <= z* - z <= F / |dF/dz(z*)|.
    const double l = fin["sigma_xx_pa"].get<double>(), z = fin["sigma_zz_pa"].get<double>();
    const double lyy = fin["sigma_yy_pa"].get<double>();
    if (std::abs(l - lyy) > exact_rel * std::abs(l)) throw Failure("the lateral stresses differ: not axisymmetric");
    double zs = 0;
    if (form == "triaxial_strength") {
      // sharp Mohr-Coulomb, principal form: (l - z)/2 = c cos(phi) - (l + z)/2 sin(phi)
      if (m.rounded) throw Failure("triaxial_strength is the sharp surface's closed form");
      zs = (l * (1 + ax.sin_phi) - 2 * m.cohesion * ax.cos_phi) / (1 - ax.sin_phi);
    } else {
      zs = ax.solve(l, [&](double s) { return ax.F(l, s); });
    }
    const double h = 1e-6 * std::abs(zs), slope = -(ax.F(l + h, zs) - ax.F(l - h, zs)) / (2 * h) / ax.dF_dz(l, zs);
    if (!(slope > 2 * m.poisson)) throw Failure("the surface's slope d sigma_zz / d sigma_lateral is not above 2 nu");
    const double R = strain_rate(stages, last, "zz", m);
    const double bound = R / (gamma * std::abs(ax.dF_dz(l, z)) * std::abs(ax.dF_dz(l, zs)));
    const double excess = zs - z, rounding = exact_rel * std::abs(zs);
    std::printf("%s: overstress bound R/(gamma |dF/dz|^2) = %.4g Pa\n", form.c_str(), bound);
    if (excess < -rounding) return report(form, "final sigma_zz (inside the surface)", z, zs, rounding);
    return report(form, "final sigma_zz", z, zs, bound + rounding);
  }
  if (form == "relaxation") {
    // held strain, uniaxial stress at the +30 deg corner: backward Euler shrinks q - q_y by
    // 1/(1 + lambda dt) a step exactly, lambda = E gamma alpha^2, alpha = (1 - sin(phi))/2 (the
    // continuous q_y + (q0 - q_y) exp(-lambda t) is its dt -> 0 limit); q0: the peak, where the hold starts
    if (m.rounded || m.sigma_T) throw Failure("relaxation is the sharp surface's closed form");
    const json& hold = stages.at(last);
    if (strain_rate(stages, last, "zz", m) != 0) throw Failure("the last stage does not hold the strain");
    const double alpha = (1 - ax.sin_phi) / 2, lambda = m.young * gamma * alpha * alpha;
    const int n = hold["steps"].get<int>();
    const double dt = (hold["end_time"].get<double>() - stages.at(last - 1)["end_time"].get<double>()) / n;
    const double qy = 2 * m.cohesion * ax.cos_phi / (1 - ax.sin_phi);
    const double q0 = -at(j, "sigma_min_pa")["zz"].get<double>();
    const double q = qy + (q0 - qy) * std::pow(1 + lambda * dt, -n);
    const double tol = exact_rel * q;
    resolves((q0 - qy) * (std::pow(1 + lambda * dt, -n) - std::exp(-lambda * dt * n)), tol); // tells BE from exp
    return report(form, "final -sigma_zz", -fin["sigma_zz_pa"].get<double>(), q, tol);
  }
  if (form == "shear_plateau") {
    // pure shear tau, stress-free normals: p = 0, theta = 0, K = 1, F = tau - c cos(phi) and
    // dF/dsigma_xy = 1/2 (tensor component), so gamma F / 2 = d eps_xy / dt: tau = c cos(phi) + 2 rate/gamma,
    // the same magnitude on the way back (a symmetric loop)
    if (m.rounded && m.apex != 0) throw Failure("shear_plateau has no apex rounding");
    const double tau_up = m.cohesion * ax.cos_phi + 2 * strain_rate(stages, last, "xy", m) / gamma;
    const double tau_back = m.cohesion * ax.cos_phi + 2 * strain_rate(stages, last - 1, "xy", m) / gamma;
    const double tol = exact_rel * tau_up;
    resolves(tau_up - m.cohesion * ax.cos_phi, tol);
    return report(form, "final sigma_xy", fin["sigma_xy_pa"].get<double>(), tau_up, tol) |
           report(form, "least sigma_xy", at(j, "sigma_min_pa")["xy"].get<double>(), -tau_back, tol);
  }
  throw Failure("no closed form \"" + form + "\" (one of cutoff_plateau, uniaxial_plateau, confined_strength, "
                "triaxial_strength, relaxation, shear_plateau)");
}

} // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: icefrac-point-check <summary.json> <form>\n");
    return 2;
  }
  try {
    std::ifstream in(argv[1]);
    if (!in) throw Failure(std::string("cannot read ") + argv[1]);
    if (std::string(argv[2]) == "dissipation") return check_dissipation(argv[1]);
    return check(json::parse(in), argv[2]);
  } catch (const std::exception& e) {
    std::printf("%s: FAIL: %s: %s\n", argv[2], argv[1], e.what());
    return 1;
  }
}
