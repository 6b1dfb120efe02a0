#pragma once
// Learning curves from runs' progress.csv files: a column against env steps, smoothed, and the
// mean and spread over the seeds of one algorithm on a common env-step grid (seed figure 1).
#include <string>
#include <vector>

namespace copo::learner {

struct ProgressTable {
  std::string path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  // Throws std::runtime_error naming the file and line when the CSV is malformed.
  static ProgressTable read(const std::string& path);
  int column(const std::string& name) const;  // throws naming the file when absent
  std::vector<double> values(const std::string& name) const;
};

struct Curve {
  std::string label;
  std::vector<double> x, mean, lo, hi;  // lo / hi: mean -/+ std over seeds (or a band column)
  std::vector<double> phase_x;          // env steps where num_agents changed (curriculum)
  int seeds = 0;
};

// Trailing moving average over `window` points (window 1: unchanged).
std::vector<double> moving_average(const std::vector<double>& y, int window);
// Linear interpolation of (x, y) at `at`, clamped to the ends.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at);

// One curve over the seeds `tables`: `column` against env_steps, smoothed over `smooth` rows,
// sampled at `points` env steps up to the shortest run; the band is the std over seeds, or with
// one seed and a `band_column` (lcf_std_deg), that column.
Curve make_curve(const std::string& label, const std::vector<ProgressTable>& tables,
                 const std::string& column, int smooth, int points,
                 const std::string& band_column = "");

}  // namespace copo::learner
