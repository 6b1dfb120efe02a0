#include "learner/policy_export.h"

#include <cmath>

#include "actor/experiment_config.h"
#include "common/config/config_error.h"
#include "common/framed_file.h"
#include "learner/checkpoint.h"

namespace copo::learner {
namespace {

constexpr FrameKind kExportFrame{"COPOEXPT", kPolicyExportFormat, "policy export"};

// The policy network of an export, checked: sizes positive, parameter count and values sound.
nn::Mlp<float> policy_network(const proto::Weights& w, const std::string& path) {
  const std::vector<int> sizes(w.sizes().begin(), w.sizes().end());
  if (sizes.size() < 2 || sizes.back() != 4)
    throw CheckpointError(path + ": the policy's layer sizes are not those of a policy");
  for (int s : sizes)
    if (s <= 0 || s > 1 << 16)
      throw CheckpointError(path + ": a policy layer size is out of range");
  nn::Mlp<float> net(sizes);
  if (static_cast<size_t>(w.params_size()) != net.num_params())
    throw CheckpointError(path + ": the policy has " + std::to_string(w.params_size()) +
                          " parameters, its layer sizes need " + std::to_string(net.num_params()));
  for (float p : w.params())
    if (!std::isfinite(p)) throw CheckpointError(path + ": the policy has a non-finite parameter");
  std::copy(w.params().begin(), w.params().end(), net.params().begin());
  return net;
}

TrainConfig saved_config(proto::Experiment e, const std::vector<std::string>& settings,
                         const std::string& path) {
  for (const std::string& kv : settings) {
    try {
      set_experiment_field(e, kv);
    } catch (const ConfigError& err) {
      throw ConfigError("--set " + kv + ": " + err.field(),
                        std::string(err.what()).substr(err.field().size() + 2));
    }
  }
  try {
    return from_saved_proto(e);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& err) {
    throw CheckpointError(path + ": its config does not load: " + err.what());
  }
}

}  // namespace

proto::PolicyExport export_policy(const proto::Checkpoint& ckpt, const std::string& source,
                                  const std::string& source_bytes) {
  proto::PolicyExport e;
  e.set_format_version(kPolicyExportFormat);
  *e.mutable_config() = ckpt.config();
  const proto::Network* policy = nullptr;
  for (const proto::Network& n : ckpt.networks())
    if (n.name() == "policy") policy = &n;
  if (!policy) throw CheckpointError(source + ": the checkpoint has no policy network");
  e.mutable_policy()->mutable_sizes()->CopyFrom(policy->sizes());
  e.mutable_policy()->mutable_params()->CopyFrom(policy->params());
  e.set_lcf_p(ckpt.lcf_p());
  e.set_lcf_q(ckpt.lcf_q());
  e.set_iteration(ckpt.iteration());
  e.set_env_steps(ckpt.env_steps());
  e.set_agent_steps(ckpt.agent_steps());
  e.set_policy_version(ckpt.policy_version());
  e.set_source(source);
  e.set_source_checksum(fnv1a64(source_bytes));
  return e;
}

void write_policy_export(const std::string& path, const proto::PolicyExport& e) {
  std::string payload;
  if (!e.SerializeToString(&payload))
    throw CheckpointError(path + ": cannot serialise the policy export");
  write_framed(path, kExportFrame, payload);
}

namespace {

proto::PolicyExport parse_export(const std::string& bytes, const std::string& path) {
  const std::string payload = checked_payload(kExportFrame, bytes, path);
  proto::PolicyExport e;
  if (!e.ParseFromString(payload))
    throw CheckpointError(path + ": the policy export's payload does not parse");
  if (e.format_version() != kPolicyExportFormat)
    throw CheckpointError(path + ": inconsistent format version");
  return e;
}

}  // namespace

proto::PolicyExport read_policy_export(const std::string& path) {
  return parse_export(read_policy_file(path, "policy export"), path);
}

TrainedPolicy load_trained_policy(const std::string& path,
                                  const std::vector<std::string>& settings) {
  const std::string bytes = read_policy_file(path, "policy file");
  proto::PolicyExport e;
  if (is_checkpoint_bytes(bytes)) {
    const proto::Checkpoint ckpt = parse_checkpoint_bytes(bytes, path);
    e = export_policy(ckpt, path, "");
  } else if (has_magic(kExportFrame, bytes)) {
    e = parse_export(bytes, path);
  } else {
    throw CheckpointError(path + ": neither a checkpoint nor a policy export (bad magic)");
  }
  TrainedPolicy t;
  t.config = saved_config(e.config(), settings, path);
  t.policy = policy_network(e.policy(), path);
  if (t.policy.sizes()[1] != t.config.hidden)
    throw CheckpointError(path + ": the policy's hidden layers (" +
                          std::to_string(t.policy.sizes()[1]) + ") are not its config's (" +
                          std::to_string(t.config.hidden) + ")");
  if (!std::isfinite(e.lcf_p()) || !std::isfinite(e.lcf_q()))
    throw CheckpointError(path + ": the LCF parameters are not finite");
  t.lcf.p = e.lcf_p();
  t.lcf.q = e.lcf_q();
  t.iteration = e.iteration();
  t.env_steps = e.env_steps();
  return t;
}

}  // namespace copo::learner
