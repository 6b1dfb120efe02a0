#include "learner/weights_import.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "learner/policy_export.h"

namespace copo::learner {

ImportedWeights read_weights_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::string magic, sizes_line;
  int version = 0;
  if (!(in >> magic >> version) || magic != "copo-weights" || version != 1)
    throw std::runtime_error(path +
                             ": not a weights file (its first line must be 'copo-weights 1')");
  std::getline(in, sizes_line);  // the rest of the first line
  if (!std::getline(in, sizes_line)) throw std::runtime_error(path + ": no layer sizes (line 2)");
  ImportedWeights w;
  std::istringstream sizes(sizes_line);
  for (int s; sizes >> s;) {
    if (s <= 0 || s > 1 << 16)
      throw std::runtime_error(path + ": line 2: a layer size is out of range");
    w.sizes.push_back(s);
  }
  if (!sizes.eof() || w.sizes.size() < 2)
    throw std::runtime_error(path + ": line 2 must hold at least two whole layer sizes");
  size_t expected = 0;
  for (size_t k = 0; k + 1 < w.sizes.size(); ++k)
    expected += size_t(w.sizes[k]) * w.sizes[k + 1] + w.sizes[k + 1];
  w.params.reserve(expected);
  for (float p; in >> p;) {
    if (!std::isfinite(p))
      throw std::runtime_error(path + ": parameter " + std::to_string(w.params.size()) +
                               " is not finite");
    w.params.push_back(p);
  }
  if (!in.eof())
    throw std::runtime_error(path + ": parameter " + std::to_string(w.params.size()) +
                             " is not a number");
  if (w.params.size() != expected)
    throw std::runtime_error(path + ": " + std::to_string(w.params.size()) +
                             " parameters, the sizes need " + std::to_string(expected));
  return w;
}

proto::PolicyExport import_policy(const proto::Experiment& config, const ImportedWeights& w,
                                  double lcf_mean, double lcf_std, const std::string& source) {
  if (!(lcf_mean > -1.0 && lcf_mean < 1.0))
    throw std::runtime_error("the LCF mean must lie in (-1, 1), got " + std::to_string(lcf_mean));
  if (!(lcf_std > 0.0 && std::isfinite(lcf_std)))
    throw std::runtime_error("the LCF stddev must be positive, got " + std::to_string(lcf_std));
  proto::PolicyExport e;
  e.set_format_version(kPolicyExportFormat);
  *e.mutable_config() = config;
  for (int s : w.sizes) e.mutable_policy()->add_sizes(s);
  for (float p : w.params) e.mutable_policy()->add_params(p);
  e.set_lcf_p(std::atanh(lcf_mean));
  e.set_lcf_q(std::log(lcf_std));
  e.set_iteration(0);
  e.set_env_steps(0);
  e.set_agent_steps(0);
  e.set_policy_version(0);
  e.set_source(source);
  return e;
}

}  // namespace copo::learner
