// The rubble record judged as the measurements are: summary.json's whole-record and window
// blocks and the panels' shares, on a short run (no window) and on a synthetic record long
// enough for one; the measured shares docs/validation.md prints, recomputed from Tables 2-3.
#include "support.hpp"

#include <rubble/driver.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

using namespace icefrac;
using namespace icefrac::rubble;

namespace {
namespace fs = std::filesystem;

nlohmann::json summary_of(const fs::path& dir) {
  nlohmann::json j;
  std::ifstream(dir / "summary.json") >> j;
  return j;
}

// the shares of summary.json's panels under `key` ("whole", "window", "measured") against the
// line loads they come from: share = mean / sum of means, cov = std / mean, max / mean (null
// where the mean is 0); mean, std and max of `loads` (three keys of each panel, or of its block)
void check_shares(const nlohmann::json& panels, const char* key, const std::array<std::string, 3>& loads, bool in_block) {
  double sum_means = 0, sum_shares = 0;
  for (const auto& p : panels) sum_means += (in_block ? p[key] : p)[loads[0]].get<double>();
  REQUIRE(sum_means > 0);
  // a few roundings of sums of 9 terms
  const double tol = 16 * std::numeric_limits<double>::epsilon();
  for (const auto& p : panels) {
    const nlohmann::json& s = p[key];
    const nlohmann::json& l = in_block ? s : p;
    const double mean = l[loads[0]].get<double>(), stdev = l[loads[1]].get<double>(), max = l[loads[2]].get<double>();
    sum_shares += s["share"].get<double>();
    CHECK(s["share"].get<double>() == Approx(mean / sum_means).epsilon(tol).margin(tol));
    if (mean > 0) {
      CHECK(s["cov"].get<double>() == Approx(stdev / mean).epsilon(tol));
      CHECK(s["max_over_mean"].get<double>() == Approx(max / mean).epsilon(tol));
    } else {
      CHECK(s["cov"].is_null());
      CHECK(s["max_over_mean"].is_null());
    }
  }
  CHECK(sum_shares == Approx(1).epsilon(tol));
}

int run_short(int event_number, const fs::path& out) {
  const std::string ev = std::to_string(event_number), dir = out.string();
  std::vector<const char*> args{"icefrac-rubble", "--event", ev.c_str(), "--duration", "0.3", "--width", "8", "--length",
                                "8", "--block", "0.76", "--layers", "1", "--coarsening", "2", "--snapshot-interval", "0",
                                "--out", dir.c_str(), "--quiet", "--threads", "1"};
  return run_cli(int(args.size()), args.data());
}

int history_rows(const fs::path& dir) {
  std::ifstream h(dir / "history.csv");
  int rows = -1; // the header
  for (std::string line; std::getline(h, line);) ++rows;
  return rows;
}
} // namespace

TEST_CASE("a short run: whole-record figures, no window (it ends before embedment), shares summing to 1", "[rubble][statistics]") {
  // coarse blocks over 0.3 s (seconds, also under asan): the front is loaded, nothing is steady
  const fs::path dir = fs::temp_directory_path() / ("icefrac_rubble_statistics_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  REQUIRE(run_short(1, dir) == 0);
  const nlohmann::json j = summary_of(dir);
  // the whole record: the figures the top-level keys give, over the record's span
  for (const char* key : {"peak_force_mn", "mean_force_mn", "std_force_mn"}) CHECK(j["whole"][key] == j[key]);
  CHECK(j["whole"]["to_s"] == j["simulated_time_s"]); // not interrupted: the last sample ends the run
  CHECK(j["whole"]["from_s"].get<double>() > 0);
  // no window: the record ends before the structure has entered the rubble by D/2
  const nlohmann::json& w = j["window"];
  CHECK(w["reached"] == false);
  CHECK(w["lower_bound_s"].get<double>() == Approx(0.5 * lighthouse_diameter / event(1).drift_speed).epsilon(1e-15));
  CHECK(w["record_end_s"] == j["simulated_time_s"]);
  CHECK(w.contains("why"));
  CHECK_FALSE(w.contains("start_s"));
  CHECK_FALSE(w.contains("mean_force_mn"));
  for (const auto& p : j["panels"]) CHECK_FALSE(p.contains("window"));
  // at the event's measured rate: 50 Hz, 15 samples in 0.3 s (the last one closes the run)
  CHECK(j["sampling_rate_hz"] == event(1).measured_rate);
  CHECK(history_rows(dir) == Approx(0.3 * event(1).measured_rate).margin(1));
  // the whole record's shares against its own line loads; the measured ones against Table 2's
  REQUIRE(j["panels"].size() == 9);
  check_shares(j["panels"], "whole", {"mean_kn_per_m", "std_kn_per_m", "max_kn_per_m"}, false);
  check_shares(j["panels"], "measured", {"measured_mean_kn_per_m", "measured_std_kn_per_m", "measured_max_kn_per_m"}, false);
  CHECK_FALSE(fs::exists(dir / "window.csv")); // nothing to mark on total_force

  // event 2 is measured at 30 Hz: its history too, and its window starts later, at (D/2)/0.15 m/s
  const fs::path dir2 = dir / "event2";
  REQUIRE(run_short(2, dir2) == 0);
  const nlohmann::json j2 = summary_of(dir2);
  CHECK(j2["sampling_rate_hz"] == 30.0);
  CHECK(history_rows(dir2) == Approx(0.3 * 30).margin(1));
  CHECK(j2["window"]["reached"] == false);
  CHECK(j2["window"]["lower_bound_s"].get<double>() == Approx(25).epsilon(1e-15));
  check_shares(j2["panels"], "measured", {"measured_mean_kn_per_m", "measured_std_kn_per_m", "measured_max_kn_per_m"}, false);
  fs::remove_all(dir);
}

TEST_CASE("a record past embedment: the window, its intervals, the 120 s maximum and the panels' window shares",
          "[rubble][statistics]") {
  // A synthetic event-1 record at 50 Hz over 40 s (no scene): the load ramps up to 15 s, then
  // fluctuates about 0.2 MN (AR(1), phi = 0.9, std ~0.05 MN); each panel carries a fixed
  // fraction f_i of it, so over any window its share is f_i / sum f and all panels have the
  // same CoV and max/mean.
  const Event& ev = event(1);
  Outcome o;
  o.rate = ev.measured_rate;
  std::mt19937_64 rng(40);
  const std::vector<double> noise = icefrac::test::ar1_series(rng, 0.9, 2000);
  const std::array<double, panel_count> f{0.05, 0.1, 0.15, 0.2, 0.25, 0.1, 0.08, 0.07, 0};
  for (std::size_t k = 0; k < noise.size(); ++k) {
    const double t = double(k + 1) / o.rate;
    const double g = std::max(0.0, 0.2e6 * std::min(1.0, t / 15) + 0.05e6 * std::sqrt(1 - 0.81) * noise[k]);
    o.time.push_back(t);
    std::array<double, panel_count> p{};
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = f[i] * g;
    o.panel.push_back(p);
    o.pt.push_back(g);
  }
  o.simulated = o.time.back();
  record_figures(ev, o);
  REQUIRE(o.window.window.reached);

  Config c;
  c.event = 1;
  c.sim = "1-1";
  const fs::path dir = fs::temp_directory_path() / ("icefrac_rubble_window_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  c.out = dir.string();
  write_summary<double>(c, o);
  const nlohmann::json w = summary_of(dir)["window"];
  CHECK(w["reached"] == true);
  CHECK(w["start_s"].get<double>() >= 15.0);
  CHECK(w["end_s"].get<double>() == o.time.back());
  CHECK(w["samples"].get<double>() == Approx((w["end_s"].get<double>() - w["start_s"].get<double>()) * o.rate + 1).margin(0.5));
  CHECK(w["steady"] == (std::abs(w["halves_mean_difference_mn"].get<double>()) <= w["halves_tolerance_mn"].get<double>()));
  const double mean = w["mean_force_mn"].get<double>(), stdev = w["std_force_mn"].get<double>();
  CHECK(w["mean_ci95_mn"][0].get<double>() < mean);
  CHECK(w["mean_ci95_mn"][1].get<double>() > mean);
  CHECK(w["std_ci95_mn"][0].get<double>() < stdev);
  CHECK(w["std_ci95_mn"][1].get<double>() > stdev);
  // the level about which the record fluctuates lies in the mean's interval (one draw: within
  // two of its half-widths, so the check is not a 5 % coin toss)
  CHECK(std::abs(mean - 0.2) <= 2 * (w["mean_ci95_mn"][1].get<double>() - mean));
  // N_eff = T / (2 tau), T the window's samples over the rate
  const double tau = w["tau_s"].get<double>();
  CHECK(w["effective_samples"].get<double>() ==
        Approx(std::min(w["samples"].get<double>(), w["samples"].get<double>() / o.rate / (2 * tau))).epsilon(1e-12));
  // the expected maximum over the measured 120 s, from blocks of 10 tau: at least the Gumbel
  // mode of one block plus beta (ln n + gamma) > 0 above it, and above the window's raw mean
  const nlohmann::json& x = w["expected_max"];
  REQUIRE_FALSE(x["force_mn"].is_null());
  CHECK(x["duration_s"] == ev.duration);
  CHECK(x["block_s"].get<double>() == Approx(std::ceil(block_taus * tau * o.rate) / o.rate).epsilon(1e-12));
  CHECK(x["blocks"].get<double>() == std::floor(w["samples"].get<double>() / std::round(x["block_s"].get<double>() * o.rate)));
  const double n = ev.duration / x["block_s"].get<double>();
  CHECK(x["force_mn"].get<double>() ==
        Approx(x["gumbel_location_mn"].get<double>() + x["gumbel_scale_mn"].get<double>() * (std::log(n) + 0.5772156649015329))
            .epsilon(1e-12));
  CHECK(x["force_mn"].get<double>() > mean);
  // every panel: share f_i / sum f over the window; one CoV and one max/mean for all loaded panels
  const nlohmann::json panels = summary_of(dir)["panels"];
  check_shares(panels, "window", {"mean_kn_per_m", "std_kn_per_m", "max_kn_per_m"}, true);
  double sum_f = 0;
  for (double v : f) sum_f += v;
  for (std::size_t i = 0; i < panel_count; ++i) {
    CHECK(panels[i]["window"]["share"].get<double>() == Approx(f[i] / sum_f).epsilon(1e-12).margin(1e-15));
    if (f[i] > 0) CHECK(panels[i]["window"]["cov"].get<double>() == Approx(panels[0]["window"]["cov"].get<double>()).epsilon(1e-12));
  }
  // total_force marks the window: window.csv outlines it at its mean, from start to end
  {
    const auto csv = open_history(dir);
    for (std::size_t k = 0; k < o.time.size(); ++k) {
      std::vector<double> row{o.time[k]};
      row.insert(row.end(), o.panel[k].begin(), o.panel[k].end());
      row.insert(row.end(), {0.0, 0.0, o.pt[k]});
      csv->row(row);
    }
    csv->close();
  }
  write_pictures(c, o);
  std::ifstream box(dir / "window.csv");
  std::vector<std::array<double, 2>> corner;
  std::string row;
  std::getline(box, row);
  CHECK(row == "time_s,force_mn");
  while (std::getline(box, row)) corner.push_back({std::stod(row), std::stod(row.substr(row.find(',') + 1))});
  REQUIRE(corner.size() == 4);
  const double start = w["start_s"].get<double>(), end = w["end_s"].get<double>();
  const double printed = 1e-5; // 6 significant digits
  CHECK(corner[0][0] == Approx(start).epsilon(printed));
  CHECK(corner[1][1] == Approx(mean).epsilon(printed));
  CHECK(corner[2][0] == Approx(end).epsilon(printed));
  CHECK(corner[3][1] == 0);
  if (fs::exists(dir / "total_force.gp")) { // gnuplot drew it: its script plots the window too
    std::ifstream gp(dir / "total_force.gp");
    const std::string script((std::istreambuf_iterator<char>(gp)), std::istreambuf_iterator<char>());
    CHECK(script.find("'window.csv'") != std::string::npos);
  } else {
    CHECK(fs::exists(dir / "total_force.svg"));
  }
  // the printed table says where the window is and what it holds
  const std::string table = comparison_table(c, o);
  CHECK(table.find("after embedment") != std::string::npos);
  CHECK(table.find("expected max over 120 s") != std::string::npos);
  CHECK(table.find("not reached") == std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("docs/validation.md's measured shares, CoV and max/mean are Tables 2-3's", "[rubble][statistics][docs]") {
  // the page prints each figure rounded (share 3 decimals, CoV 2, max/mean 1, "-" where the
  // mean is 0); every printed figure must be the rounding of what scene_data gives
  std::ifstream page(fs::path(ICEFRAC_TEST_DATA_DIR) / ".." / ".." / "docs" / "validation.md");
  REQUIRE(page);
  const std::string header = "| panel | event 1 share | CoV | max/mean | event 2 share | CoV | max/mean |";
  std::string line;
  while (std::getline(page, line) && line != header) {}
  REQUIRE(line == header);
  std::getline(page, line); // |---|
  const std::array<Shares, 2> measured{measured_shares(1), measured_shares(2)};
  REQUIRE(measured[0]);
  REQUIRE(measured[1]);
  int rows = 0;
  while (std::getline(page, line) && line.rfind("| ", 0) == 0) {
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    for (std::string cell; std::getline(ss, cell, '|');) cells.push_back(cell.substr(1, cell.size() - 2));
    REQUIRE(cells.size() == 7);
    const auto i = std::size_t(std::stoi(cells[0]) - 1);
    REQUIRE(i == std::size_t(rows));
    for (std::size_t e = 0; e < 2; ++e) {
      const LoadShare& s = (*measured[e])[i];
      const double value[3] = {s.share, s.cov, s.max_over_mean};
      const int decimals[3] = {3, 2, 1};
      for (int q = 0; q < 3; ++q) {
        const std::string& cell = cells[1 + 3 * e + std::size_t(q)];
        if (std::isnan(value[q])) {
          CHECK(cell == "-");
          continue;
        }
        // half a unit of the last printed digit
        CHECK(std::abs(std::stod(cell) - value[q]) <= 0.5 * std::pow(10.0, -decimals[q]) + 1e-12);
      }
    }
    ++rows;
  }
  CHECK(rows == panel_count);
}
