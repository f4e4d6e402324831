#pragma once
// Shared test helpers: tolerances from the scalar's epsilon, random tensors, reference CSVs.
#include <icefrac/core/error.hpp>
#include <icefrac/core/tensor.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace icefrac::test {

template <class T> constexpr T eps = std::numeric_limits<T>::epsilon();

/// |a - b| <= tol * scale, with a message that prints both.
template <class T> bool close(T a, T b, T tol, T scale) { return std::abs(a - b) <= tol * scale; }

template <class T> Sym6<T> random_sym6(std::mt19937_64& rng, T magnitude) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Sym6<T> m;
  for (int k = 0; k < 6; ++k) m[k] = T(u(rng) * magnitude);
  return m;
}

/// Uniform numbers from a fixed-seed std::mt19937_64 and the top 53 bits of each draw: the same
/// sequence on every platform (the std distributions' algorithms are unspecified, so their
/// numbers differ between standard libraries).
struct Uniform {
  std::mt19937_64 rng;
  explicit Uniform(std::uint64_t seed) : rng(seed) {}
  double operator()() { return double(rng() >> 11) * 0x1p-53; }                   ///< [0, 1)
  double operator()(double lo, double hi) { return lo + (hi - lo) * (*this)(); } ///< [lo, hi)
};

/// A diagonal Mandel tensor diag(a, b, c): principal stresses or strains along the axes.
template <class T> Sym6<T> diag(T a, T b, T c) {
  Sym6<T> m = Sym6<T>::Zero();
  m << a, b, c, T(0), T(0), T(0);
  return m;
}

/// Checks that `fn` throws a ParameterError that names `parameter`.
template <class F> void require_parameter_error(F&& fn, const char* parameter) {
  try {
    fn();
    FAIL("no ParameterError for " << parameter);
  } catch (const ParameterError& e) {
    CHECK(e.parameter() == parameter);
  }
}

/// The parameter a ParameterError from `make` names, or "no error" when it throws none.
template <class F> std::string parameter_named_by(F&& make) {
  try {
    make();
  } catch (const ParameterError& e) {
    return e.parameter();
  }
  return "no error";
}

/// A random rotation matrix (uniform enough for invariance tests: QR of a Gaussian matrix).
template <class T> Mat3<T> random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix3d A;
  for (int i = 0; i < 9; ++i) A.data()[i] = n(rng);
  Eigen::HouseholderQR<Eigen::Matrix3d> qr(A);
  Eigen::Matrix3d Q = qr.householderQ();
  if (Q.determinant() < 0) Q.col(0) *= -1.0;
  return Q.cast<T>();
}

/// A table read from a CSV whose leading lines starting with '#' are comments; first other
/// line is the header. Cells are kept as strings; `num` parses one.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return int(i);
    throw std::runtime_error("no column " + name);
  }
  double num(size_t row, const std::string& name) const { return std::stod(rows[row][size_t(col(name))]); }
  const std::string& str(size_t row, const std::string& name) const { return rows[row][size_t(col(name))]; }
};

inline std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    cells.push_back(cell);
  }
  return cells;
}

inline Table read_csv(const std::string& file) {
  std::ifstream in(std::string(ICEFRAC_TEST_DATA_DIR) + "/" + file);
  if (!in) throw std::runtime_error("cannot open test data " + file);
  Table t;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (t.header.empty())
      t.header = split_csv(line);
    else
      t.rows.push_back(split_csv(line));
  }
  return t;
}

/// A uniform draw in (0, 1) from the engine's 53 high bits: the same numbers on every standard
/// library (std's distributions are not specified bit for bit).
inline double unit_uniform(std::mt19937_64& rng) { return (double(rng() >> 11) + 0.5) * 0x1p-53; }

/// A standard normal draw by Box-Muller (one of the pair; portable like unit_uniform).
inline double standard_normal(std::mt19937_64& rng) {
  const double u = unit_uniform(rng), v = unit_uniform(rng);
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * 3.141592653589793 * v);
}

/// N samples of the stationary AR(1) series x_k = phi x_{k-1} + e_k, e_k standard normal
/// (x_0 drawn from the stationary law, variance 1/(1 - phi^2)).
inline std::vector<double> ar1_series(std::mt19937_64& rng, double phi, std::size_t n) {
  std::vector<double> x(n);
  x[0] = standard_normal(rng) / std::sqrt(1 - phi * phi);
  for (std::size_t k = 1; k < n; ++k) x[k] = phi * x[k - 1] + standard_normal(rng);
  return x;
}

} // namespace icefrac::test
