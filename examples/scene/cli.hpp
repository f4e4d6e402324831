#pragma once
// One command-line path for every driver: parse, run, and map what went wrong to one exit code
// and one line on stderr, "<program>: <what>", naming the option, parameter or file.
//   0    the run finished
//   1    the run failed: a file that cannot be written (WriteError), a state that turned
//        non-finite (the summary names the step), any other runtime error
//   2    a bad option, parameter or input file: CLI11's parse errors, icefrac::ParameterError,
//        scene::InputError (an option that conflicts with another, a malformed packing file, a
//        scene over the memory budget)
//   130  interrupted by SIGINT (Ctrl-C), 143 by SIGTERM: the run folder holds what was done,
//        its summary marked "interrupted"
#include "input_error.hpp"
#include "stop.hpp"

#include <icefrac/core/error.hpp>

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

namespace icefrac::scene {

enum ExitCode : int { exit_done = 0, exit_failed = 1, exit_bad_input = 2, exit_interrupted = 130, exit_terminated = 143 };

inline constexpr const char* exit_codes_help =
    "Exit codes: 0 done; 1 the run failed (a write failed, the state turned non-finite); 2 a bad option, parameter "
    "or input file (one line on stderr naming it); 130 interrupted by SIGINT, 143 by SIGTERM (the run folder holds "
    "what was done, summary.json says \"interrupted\": true).";

/// A CLI11 check: a finite number > lo (strict) or >= lo, with a short message naming the bound
/// (CLI11's PositiveNumber prints its whole range, up to DBL_MAX).
inline CLI::Validator at_least(double lo, bool strict) {
  char bound[48];
  std::snprintf(bound, sizeof bound, "%s %g", strict ? ">" : ">=", lo);
  const std::string name = bound;
  return CLI::Validator(
      [lo, strict, name](std::string& in) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(in.c_str(), &end);
        if (end == in.c_str() || *end != '\0' || !std::isfinite(v) || (strict ? !(v > lo) : !(v >= lo)))
          return "must be a number " + name + ", got '" + in + "'";
        return {};
      },
      name);
}
/// A CLI11 check: a finite number in [lo, hi], the range named in the message. Physical options
/// take a range of meaning (a modulus of 1e300 Pa or a denormal one is refused, not run).
inline CLI::Validator in_range(double lo, double hi) {
  char bound[64];
  std::snprintf(bound, sizeof bound, "[%g, %g]", lo, hi);
  const std::string name = bound;
  return CLI::Validator(
      [lo, hi, name](std::string& in) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(in.c_str(), &end);
        if (end == in.c_str() || *end != '\0' || !std::isfinite(v) || !(v >= lo && v <= hi))
          return "must be a number in " + name + ", got '" + in + "'";
        return {};
      },
      name);
}
inline const CLI::Validator positive_number = at_least(0, true);
inline const CLI::Validator non_negative_number = at_least(0, false);

/// Parses argv into app (its --help gets the exit codes as footer), then returns body()'s exit
/// code, or the code of what it threw (Interrupted: the signal's code, 130 or 143).
template <class Body> int run_cli(CLI::App& app, int argc, const char* const* argv, Body&& body) {
  const std::string program = argc > 0 ? std::filesystem::path(argv[0]).filename().string() : std::string("icefrac");
  const auto fail = [&](int code, const char* what) {
    std::fprintf(stderr, "%s: %s\n", program.c_str(), what);
    return code;
  };
  app.footer(exit_codes_help);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(exit_bad_input, e.what());
  }
  try {
    return body();
  } catch (const ParameterError& e) {
    return fail(exit_bad_input, e.what());
  } catch (const InputError& e) {
    return fail(exit_bad_input, e.what());
  } catch (const Interrupted& e) {
    return fail(interrupt_exit_code() ? interrupt_exit_code() : exit_interrupted, e.what());
  } catch (const std::exception& e) {
    return fail(exit_failed, e.what());
  }
}

} // namespace icefrac::scene
