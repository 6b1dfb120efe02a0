#pragma once
// Learning-curve charts (copo_plot): curves read from runs' progress.csv files, one per
// "LABEL=RUN_DIR[,RUN_DIR...]" (its seeds: mean line, std band; CL's curriculum phases dashed),
// drawn with Cairo as a PNG.
#include <string>
#include <vector>

#include "learner/progress_curves.h"

namespace copo::learner {

// Throws std::runtime_error naming a malformed spec or an unreadable file.
std::vector<Curve> read_curves(const std::vector<std::string>& specs, const std::string& column,
                               int smooth, int points, const std::string& band_column);

struct ChartOptions {
  std::string out = "curves.png", column = "success_rate", title, ylabel;
  int width = 1000, height = 600;
};
// Throws std::runtime_error when the PNG cannot be written.
void write_curve_chart(const std::vector<Curve>& curves, const ChartOptions& o);

}  // namespace copo::learner
