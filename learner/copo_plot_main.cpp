// copo_plot: learning curves as PNG from runs' progress.csv files. Each curve is one algorithm:
// LABEL=RUN_DIR[,RUN_DIR...] (its seeds); the line is the mean over seeds and the band the std
// (seed figure 1). Curriculum phases (CL) are marked where the agent count changes (figure 2);
// --column lcf_mean_deg --band-column lcf_std_deg draws the LCF over training (figure 3).
// Usage: copo_plot --out curves.png [--column success_rate] [--title T] [--smooth 5]
//        CoPO=runs/a,runs/b IPO=runs/c
#include <CLI/CLI.hpp>
#include <cstdio>

#include "learner/curve_chart.h"

int main(int argc, char** argv) {
  CLI::App app{"Learning curves (PNG) from progress.csv files"};
  copo::learner::ChartOptions o;
  std::string band_column;
  int smooth = 5, points = 200;
  std::vector<std::string> specs;
  app.add_option("--out", o.out, "PNG to write");
  app.add_option("--column", o.column, "progress.csv column on the y axis");
  app.add_option("--band-column", band_column,
                 "with one run per curve: a column drawn as the band (e.g. lcf_std_deg)");
  app.add_option("--title", o.title, "title (default: the column)");
  app.add_option("--ylabel", o.ylabel, "y axis label (default: the column)");
  app.add_option("--smooth", smooth, "moving average over this many iterations")
      ->check(CLI::Range(1, 1000));
  app.add_option("--width", o.width)->check(CLI::Range(300, 6000));
  app.add_option("--height", o.height)->check(CLI::Range(200, 4000));
  app.add_option("curves", specs, "LABEL=RUN_DIR[,RUN_DIR...] (a run directory or a CSV)")
      ->required();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto curves = copo::learner::read_curves(specs, o.column, smooth, points, band_column);
    copo::learner::write_curve_chart(curves, o);
    std::printf("wrote %s (%zu curves)\n", o.out.c_str(), curves.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_plot: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
