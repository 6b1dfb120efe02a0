#include "learner/progress_curves.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace copo::learner {

ProgressTable ProgressTable::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  ProgressTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file");
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) t.columns.push_back(c);
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) {
      try {
        size_t used = 0;
        row.push_back(std::stod(c, &used));
        if (used != c.size()) throw std::invalid_argument(c);
      } catch (const std::exception&) {
        throw std::runtime_error(path + ":" + std::to_string(number) + ": '" + c +
                                 "' is not a number");
      }
    }
    if (row.size() != t.columns.size())
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " +
                               std::to_string(row.size()) + " values, the header has " +
                               std::to_string(t.columns.size()));
    t.rows.push_back(std::move(row));
  }
  return t;
}

int ProgressTable::column(const std::string& name) const {
  for (size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return static_cast<int>(k);
  throw std::runtime_error(path + ": no column '" + name + "'");
}

std::vector<double> ProgressTable::values(const std::string& name) const {
  const int c = column(name);
  std::vector<double> v;
  for (const auto& r : rows) v.push_back(r[c]);
  return v;
}

std::vector<double> moving_average(const std::vector<double>& y, int window) {
  std::vector<double> out(y.size());
  double sum = 0;
  for (size_t k = 0; k < y.size(); ++k) {
    sum += y[k];
    if (k >= static_cast<size_t>(window)) sum -= y[k - window];
    out[k] = sum / std::min<double>(k + 1, window);
  }
  return out;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (x.empty()) return 0.0;
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const size_t k = std::upper_bound(x.begin(), x.end(), at) - x.begin();
  const double t = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + t * (y[k] - y[k - 1]);
}

Curve make_curve(const std::string& label, const std::vector<ProgressTable>& tables,
                 const std::string& column, int smooth, int points,
                 const std::string& band_column) {
  if (tables.empty()) throw std::invalid_argument(label + ": no runs");
  Curve c;
  c.label = label;
  c.seeds = static_cast<int>(tables.size());
  double x_max = 1e300, x_min = 0;
  std::vector<std::vector<double>> xs, ys, bands;
  for (const auto& t : tables) {
    if (t.rows.empty()) throw std::runtime_error(t.path + ": no rows yet");
    xs.push_back(t.values("env_steps"));
    ys.push_back(moving_average(t.values(column), smooth));
    if (!band_column.empty()) bands.push_back(moving_average(t.values(band_column), smooth));
    x_max = std::min(x_max, xs.back().back());
    x_min = std::max(x_min, xs.back().front());
  }
  // Curriculum phases: where the first run's agent count changes.
  const auto& t0 = tables.front();
  const auto agents = std::find(t0.columns.begin(), t0.columns.end(), "num_agents");
  if (agents != t0.columns.end()) {
    const int col = static_cast<int>(agents - t0.columns.begin()), xcol = t0.column("env_steps");
    for (size_t k = 1; k < t0.rows.size(); ++k)
      if (t0.rows[k][col] != t0.rows[k - 1][col] && t0.rows[k - 1][col] > 0)
        c.phase_x.push_back(t0.rows[k - 1][xcol]);
  }
  const int n = std::max(2, points);
  for (int i = 0; i < n; ++i) {
    const double at = x_min + (x_max - x_min) * i / (n - 1);
    double m = 0, s = 0;
    std::vector<double> v;
    for (size_t r = 0; r < tables.size(); ++r) v.push_back(interpolate(xs[r], ys[r], at));
    for (double a : v) m += a;
    m /= v.size();
    for (double a : v) s += (a - m) * (a - m);
    s = std::sqrt(s / v.size());
    if (tables.size() == 1 && !bands.empty()) s = interpolate(xs[0], bands[0], at);
    c.x.push_back(at);
    c.mean.push_back(m);
    c.lo.push_back(m - s);
    c.hi.push_back(m + s);
  }
  return c;
}

}  // namespace copo::learner
