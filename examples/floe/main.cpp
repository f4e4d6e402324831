// icefrac-floe: seed 000's ice floe (10 m diameter, 1 m thick, 0.2 m/s) against a rigid
// structure, with fragmenting elastic-viscoplastic discrete elements. Writes a run folder:
// summary.json, history.csv, vtk/ snapshots and the force history with and without
// fragmentation (force.png through gnuplot, or force.svg).
#include "floe.hpp"
#include "run.hpp"

#include <scene/cli.hpp>
#include <scene/output.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>

using namespace icefrac;
using T = double;

int main(int argc, char** argv) {
  scene::passive_waits_by_default(argv);
  floe::Params<T> p;
  CLI::App app{"icefrac-floe: an ice floe that fragments against a structure (seed 000)"};
  std::string out = "runs/floe", structure = "wall";
  bool no_fragmentation = false, plane_strain = false, compare = true, quiet = false;
  int snapshots = 10, threads = 0;
  double phi_deg = 30;
  app.add_option("--out", out, "run folder");
  app.add_option("--element-size", p.element_size, "Voronoi cell spacing [m]")->check(scene::in_range(0.01, 10));
  app.add_option("--radius", p.radius, "floe radius [m]")->check(scene::in_range(0.1, 1000));
  app.add_option("--thickness", p.thickness, "floe thickness [m]")->check(scene::in_range(0.01, 100));
  app.add_option("--speed", p.speed, "approach speed [m/s]")->check(scene::in_range(1e-4, 100));
  app.add_option("--density", p.density, "ice density [kg/m^3]")->check(scene::in_range(1, 1e5));
  app.add_option("--young", p.young, "Young's modulus [Pa]")->check(scene::in_range(1e6, 1e12));
  app.add_option("--poisson", p.poisson, "Poisson's ratio [-]")->check(scene::in_range(-0.99, 0.49));
  app.add_option("--cohesion", p.cohesion, "Mohr-Coulomb cohesion c [Pa]")->check(scene::in_range(1e3, 1e9));
  app.add_option("--friction-angle", phi_deg, "Mohr-Coulomb friction angle [deg]")->check(scene::in_range(0, 89));
  app.add_option("--tension-cutoff", p.tension_cutoff, "yield tension cut-off sigma_T [Pa]")->check(scene::in_range(0, 1e9));
  app.add_option("--fluidity", p.fluidity, "Perzyna fluidity gamma [1/(Pa s)]")->check(scene::in_range(0, 1));
  app.add_option("--strength-ref", p.strength_ref, "tensile fragmentation strength at --strength-size [Pa]")->check(scene::in_range(1e3, 1e9));
  app.add_option("--strength-size", p.strength_size, "reference size of the strength law [m]")->check(scene::in_range(1e-3, 100));
  app.add_option("--strength-exponent", p.strength_exponent, "size exponent m, sigma_T ~ d^-m [-]")->check(scene::in_range(0, 2));
  app.add_option("--min-fragment", p.min_fragment, "minimum fragment size d_min [m]")->check(scene::in_range(0, 100));
  app.add_option("--damping", p.contact_damping, "contact damping, fraction of critical [-]")->check(scene::in_range(0, 1));
  app.add_option("--stabilization", p.stabilization, "residual spring coefficient c_s [-]")->check(scene::in_range(0, 10));
  app.add_option("--structure", structure, "wall (rigid flat face) or pier (rigid circular pier)")
      ->check(CLI::IsMember({"wall", "pier"}));
  app.add_option("--pier-radius", p.pier_radius, "pier radius [m]")->check(scene::in_range(0.01, 100));
  app.add_option("--duration", p.duration, "simulated time [s]")->check(scene::in_range(1e-6, 100));
  app.add_option("--safety", p.safety, "time step safety factor [-]")->check(scene::in_range(0.01, 0.9));
  app.add_option("--seed", p.seed, "tessellation and conjugate-plane seed");
  app.add_option("--snapshots", snapshots, "VTK snapshots over the run (0: none; at most 1000)")->check(CLI::Range(0, 1000));
  app.add_option("--threads", threads, "OpenMP threads (0: default)")->check(CLI::Range(0, 1024));
  app.add_flag("--no-fragmentation", no_fragmentation, "the same scene with fragmentation switched off");
  app.add_flag("--plane-strain", plane_strain, "plane strain instead of plane stress");
  app.add_flag("!--no-compare", compare, "skip the companion run without fragmentation");
  app.add_flag("--quiet", quiet, "no progress line");
  return scene::run_cli(app, argc, argv, [&] {
    p.friction_angle = deg(phi_deg);
    p.fragmentation = !no_fragmentation;
    p.plane_stress = !plane_strain;
    p.structure = structure == "pier" ? floe::Structure::pier : floe::Structure::wall;
    if (threads > 0) scene::set_threads(threads);
    scene::catch_interrupt();
    // about 2 kB an element with its bonds and contacts, refused before the tessellation
    const double elements = std::numbers::pi * p.radius * p.radius / (p.element_size * p.element_size);
    scene::check_memory(2000 * elements, "a floe of about " + std::to_string(std::llround(elements)) + " elements (--radius, --element-size)");
    const std::filesystem::path dir(out);
    scene::make_run_folder(dir, false);
    const floe::RunResult main_run = floe::run<T>(p, dir, "history.csv", snapshots, !quiet, "floe");
    nlohmann::json j = floe::summary_json(main_run);
    if (!main_run.failed.empty()) {
      scene::write_file_atomic(dir / "summary.json", j.dump(2) + '\n');
      throw std::runtime_error(main_run.failed + "; " + out + " holds the rows before it");
    }
    std::filesystem::path force_plot;
    if (compare && p.fragmentation && !main_run.interrupted) {
      floe::Params<T> q = p;
      q.fragmentation = false;
      const floe::RunResult ref = floe::run<T>(q, dir, "history_no_fragmentation.csv", 0, !quiet, "floe (no fragmentation)");
      j["no_fragmentation"] = floe::summary_json(ref);
      j["interrupted"] = ref.interrupted; // the companion run counts too
      if (!ref.failed.empty()) {
        scene::write_file_atomic(dir / "summary.json", j.dump(2) + '\n');
        throw std::runtime_error(ref.failed + " (run without fragmentation); " + out + " holds the rows before it");
      }
      // after the peak of the fragmenting run, over the window where both runs still touch
      const double t0 = main_run.time_of_peak_s;
      const double t1 = std::min(main_run.last_contact_s > 0 ? main_run.last_contact_s : p.duration,
                                 ref.last_contact_s > 0 ? ref.last_contact_s : p.duration);
      const double with = floe::mean_force(main_run.time, main_run.force, t0, t1);
      const double without = floe::mean_force(ref.time, ref.force, t0, t1);
      j["ratio_window_s"] = {t0, t1};
      j["mean_force_in_window_n"] = with;
      j["mean_force_in_window_no_fragmentation_n"] = without;
      j["force_ratio_after_peak"] = without > 0 ? with / without : 0.0;
      j["peak_ratio"] = ref.peak_force_n > 0 ? main_run.peak_force_n / ref.peak_force_n : 0.0;
      force_plot = floe::plot_force(dir, {"history.csv", "history_no_fragmentation.csv"}, {"with fragmentation", "without fragmentation"});
    } else {
      force_plot = floe::plot_force(dir, {"history.csv"}, {p.fragmentation ? "with fragmentation" : "without fragmentation"});
    }
    j["force_plot"] = force_plot.filename().string();
    scene::write_file_atomic(dir / "summary.json", j.dump(2) + '\n');
    std::printf("icefrac-floe: %d elements, peak %.3f MN at %.4f s, %d fragments, energy balance %.2f %%, %.1f s -> %s\n",
                main_run.elements, main_run.peak_force_n / 1e6, main_run.time_of_peak_s, main_run.fragments,
                100 * main_run.energy_balance_error, main_run.wall_time_s, (dir / "summary.json").string().c_str());
    if (j.contains("force_ratio_after_peak"))
      std::printf("icefrac-floe: mean force after the peak, with / without fragmentation = %.3f\n", double(j["force_ratio_after_peak"]));
    return j["interrupted"].get<bool>() ? scene::interrupt_exit_code() : scene::exit_done;
  });
}
