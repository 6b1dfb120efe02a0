#include "learner/export_options.h"

namespace copo::learner {

void add_export_options(CLI::App& app, ExportOptions& o) {
  auto* c = app.add_option("--checkpoint", o.checkpoint, "a checkpoint.bin");
  app.add_option("--show-config", o.show,
                 "print the config that an export or a checkpoint was trained with, and exit");
  app.add_option("--out", o.out, "the export to write (with --checkpoint)");
  app.add_option("--run-dir", o.run_dir, "export a run directory's checkpoint and snapshots")
      ->excludes(c);
  auto* w =
      app.add_option("--import-weights", o.weights,
                     "a weights file (deploy/campaign/import_authors_policy.py) to export with "
                     "--config, --out and the LCF")
          ->excludes(c);
  app.add_option("--config", o.config, "with --import-weights: the experiment config it runs under")
      ->needs(w);
  app.add_option("--lcf-mean", o.lcf_mean, "with --import-weights: the LCF mean (u, degrees / 90)")
      ->needs(w);
  app.add_option("--lcf-std", o.lcf_std, "with --import-weights: the LCF stddev (u)")->needs(w);
  app.add_flag("--list-scenes", o.list_scenes, "print the registered scenes' names, and exit");
}

}  // namespace copo::learner
