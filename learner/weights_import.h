#pragma once
// Policies trained elsewhere as policy exports: a network's layer sizes and parameters from a
// plain text file (deploy/campaign/import_authors_policy.py writes one from the authors' released
// .npz checkpoints), with an experiment config and an LCF distribution, so that copo_eval and
// copo_render run them in our scenes like any trained population.
#include <string>
#include <vector>

#include "common/proto/policy_export.pb.h"

namespace copo::learner {

struct ImportedWeights {
  std::vector<int> sizes;  // input first
  std::vector<float>
      params;  // common/nn/mlp.h's layout: per layer weight (out x in, column-major), bias
};

// The text format: "copo-weights 1", then the sizes on one line, then the parameters, separated
// by white space. Throws std::runtime_error naming the file and what is wrong.
ImportedWeights read_weights_text(const std::string& path);

// An export of `w` under `config` (its policy sizes are checked when it is loaded) with the LCF
// distribution of mean `lcf_mean` in (-1, 1) and stddev `lcf_std` > 0 (u units; degrees / 90).
proto::PolicyExport import_policy(const proto::Experiment& config, const ImportedWeights& w,
                                  double lcf_mean, double lcf_std, const std::string& source);

}  // namespace copo::learner
