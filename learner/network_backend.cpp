#include "learner/network_backend.h"

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "common/nn/dnnl_mlp.h"

namespace copo::learner {

void NetworkBackend::values_gradient(const Mat<float>&, int, int, const ValueGradient&) {
  throw std::logic_error(describe() + " computes the value nets only as one set");
}
void NetworkBackend::load_values(int, int) {
  throw std::logic_error(describe() + " computes the value nets only as one set");
}

void NetworkBackend::retain(PolicyNet net, const Mat<float>& x) {
  retained_x_[net == PolicyNet::kOld] = &x;
}
void NetworkBackend::retained_gradient(PolicyNet net, const int* cols, int count,
                                       const OutputGradient& loss) {
  const Mat<float>* kept = retained_x_[net == PolicyNet::kOld];
  if (!kept) throw std::logic_error(describe() + ": retained_gradient before retain");
  const Mat<float>& x = *kept;
  Mat<float>& g = gathered_x_[net == PolicyNet::kOld];
  g.resize(x.rows(), count);
  for (int j = 0; j < count; ++j) g.col(j) = x.col(cols[j]);
  gradient(net, g, loss);
}

namespace {

// The Eigen reference: whole batches through Mlp, as the learner always ran.
class EigenBackend : public NetworkBackend {
 public:
  EigenBackend(nn::Mlp<float>* policy, nn::Mlp<float>* old_policy,
               std::vector<nn::Mlp<float>>* values)
      : policy_(policy), old_(old_policy), values_(values) {}
  std::string describe() const override { return "eigen fp32"; }
  void load(PolicyNet) override {}
  void load_values() override {}
  Mat<float> forward(PolicyNet net, const Mat<float>& x) override {
    return pick(net).forward(x, ws_);
  }
  void gradient(PolicyNet net, const Mat<float>& x, const OutputGradient& loss) override {
    nn::Mlp<float>& m = pick(net);
    m.zero_grad();
    const Mat<float>& out = m.forward(x, ws_);
    loss(out, 0, d_out_);
    m.backward(d_out_, ws_);
  }
  void values_forward(const Mat<float>& x, int count, Vec<float>* out) override {
    for (int s = 0; s < count; ++s) out[s] = (*values_)[s].forward(x, ws_).row(0).transpose();
  }
  void values_gradient(const Mat<float>& x, int count, const ValueGradient& loss) override {
    for (int s = 0; s < count; ++s) {
      nn::Mlp<float>& v = (*values_)[s];
      v.zero_grad();
      const Vec<float> pred = v.forward(x, ws_).row(0).transpose();
      loss(s, pred, d_v_);
      v.backward(d_v_.transpose(), ws_);
    }
  }

 private:
  nn::Mlp<float>& pick(PolicyNet net) { return net == PolicyNet::kOld ? *old_ : *policy_; }
  nn::Mlp<float>*policy_, *old_;
  std::vector<nn::Mlp<float>>* values_;
  nn::Mlp<float>::Workspace ws_;
  Mat<float> d_out_;
  Vec<float> d_v_;
};

// oneDNN: batches larger than a chunk run chunk by chunk (the activations of a chunk stay in
// cache, and the products of every chunk are those of a minibatch, so a sample's outputs do not
// depend on which pass computes them).
class DnnlBackend : public NetworkBackend {
 public:
  DnnlBackend(const TrainConfig& c, nn::Precision p, nn::Mlp<float>* policy,
              nn::Mlp<float>* old_policy, std::vector<nn::Mlp<float>>* values)
      : chunk_(c.minibatch),
        policy_(policy),
        old_(old_policy),
        values_(values),
        precision_(p),
        fast_policy_(*policy, p),
        fast_old_(*old_policy, p),
        fast_values_(pointers(*values), p) {}

  std::string describe() const override {
    const nn::CpuMatmulSupport cpu = nn::cpu_matmul_support();
    nn::GemmDesc d =
        nn::gemm_desc(chunk_, policy_->sizes()[1], policy_->sizes()[2], policy_->sizes()[1], false,
                      policy_->sizes()[2], false, policy_->sizes()[2]);
    d.bf16 = bf16();
    return std::string("onednn ") + nn::precision_name(fast_policy_.precision()) + " (isa " +
           cpu.isa + ", kernel " + nn::gemm_kernel(d) + ")";
  }
  bool bf16() const override { return fast_policy_.precision() == nn::Precision::kBf16; }
  void load(PolicyNet net) override {
    if (net == PolicyNet::kOld)
      fast_old_.load(*old_);
    else
      fast_policy_.load(*policy_);
  }
  void load_values() override { fast_values_.load(pointers(*values_)); }

  Mat<float> forward(PolicyNet net, const Mat<float>& x) override {
    nn::DnnlMlp& m = pick(net);
    const int n = static_cast<int>(x.cols()), outs = policy_->output_size();
    Mat<float> out(outs, n);
    for (int begin = 0; begin < n; begin += chunk_) {
      const int len = std::min(chunk_, n - begin);
      const float* y = m.forward(x.data() + size_t(begin) * x.rows(), len);
      std::copy(y, y + size_t(len) * outs, out.data() + size_t(begin) * outs);
    }
    return out;
  }

  void gradient(PolicyNet net, const Mat<float>& x, const OutputGradient& loss) override {
    nn::DnnlMlp& m = pick(net);
    nn::Mlp<float>& target = net == PolicyNet::kOld ? *old_ : *policy_;
    // Each net its own buffers: the LCF step runs both nets' gradients at once.
    Mat<float>& out = out_[net == PolicyNet::kOld];
    Mat<float>& d_out = d_out_[net == PolicyNet::kOld];
    const int n = static_cast<int>(x.cols()), outs = policy_->output_size();
    for (int begin = 0; begin < n; begin += chunk_) {
      const int len = std::min(chunk_, n - begin);
      const float* y = m.forward(x.data() + size_t(begin) * x.rows(), len);
      out = Eigen::Map<const Mat<float>>(y, outs, len);
      loss(out, begin, d_out);
      m.backward(d_out.data(), target.grads(), begin > 0);
    }
  }

  void retain(PolicyNet net, const Mat<float>& x) override {
    nn::DnnlMlp& m = pick(net);
    nn::DnnlMlp::Activations& store = retained_[net == PolicyNet::kOld];
    const int n = static_cast<int>(x.cols());
    for (int begin = 0; begin < n; begin += chunk_) {
      const int len = std::min(chunk_, n - begin);
      m.forward(x.data() + size_t(begin) * x.rows(), len);
      m.save_activations(store, begin, n);
    }
  }

  void retained_gradient(PolicyNet net, const int* cols, int count,
                         const OutputGradient& loss) override {
    nn::DnnlMlp& m = pick(net);
    nn::Mlp<float>& target = net == PolicyNet::kOld ? *old_ : *policy_;
    Mat<float>& out = out_[net == PolicyNet::kOld];
    Mat<float>& d_out = d_out_[net == PolicyNet::kOld];
    const int outs = policy_->output_size();
    for (int begin = 0; begin < count; begin += chunk_) {
      const int len = std::min(chunk_, count - begin);
      const float* y = m.use_activations(retained_[net == PolicyNet::kOld], cols + begin, len);
      out = Eigen::Map<const Mat<float>>(y, outs, len);
      loss(out, begin, d_out);
      m.backward(d_out.data(), target.grads(), begin > 0);
    }
  }

  void values_forward(const Mat<float>& x, int count, Vec<float>* out) override {
    const int n = static_cast<int>(x.cols());
    for (int s = 0; s < count; ++s) out[s].resize(n);
    for (int begin = 0; begin < n; begin += chunk_) {
      const int len = std::min(chunk_, n - begin);
      const float* v = fast_values_.forward(x.data() + size_t(begin) * x.rows(), len, count);
      for (int s = 0; s < count; ++s)
        std::copy(v + size_t(s) * len, v + size_t(s + 1) * len, out[s].data() + begin);
    }
  }

  void values_gradient(const Mat<float>& x, int count, const ValueGradient& loss) override {
    values_gradient_of(fast_values_, whole_scratch_, 0, count, x, loss);
  }

  bool concurrent() const override { return true; }
  void values_gradient(const Mat<float>& x, int first, int count,
                       const ValueGradient& loss) override {
    Part& part = value_part(first, count);
    values_gradient_of(part.nets, part.scratch, first, count, x, loss);
  }
  void load_values(int first, int count) override {
    std::vector<const nn::Mlp<float>*> nets;
    for (int s = first; s < first + count; ++s) nets.push_back(&(*values_)[s]);
    value_part(first, count).nets.load(nets);
  }

 private:
  struct ValueScratch {
    Vec<float> pred, d_v;
    std::vector<float> dv;
  };
  struct Part {
    nn::FusedValueNets nets;
    ValueScratch scratch;
  };

  // Nets [first, first + count) of the value set, fused as one computation of their own (built
  // on first use; a part's buffers are its own, so two parts can run at once).
  Part& value_part(int first, int count) {
    std::lock_guard<std::mutex> lock(parts_mutex_);
    auto it = parts_.find({first, count});
    if (it == parts_.end()) {
      if (first < 0 || count < 1 || first + count > static_cast<int>(values_->size()))
        throw std::invalid_argument("value nets " + std::to_string(first) + ".." +
                                    std::to_string(first + count - 1) + " of " +
                                    std::to_string(values_->size()));
      std::vector<const nn::Mlp<float>*> nets;
      for (int s = first; s < first + count; ++s) nets.push_back(&(*values_)[s]);
      it = parts_
               .emplace(std::pair{first, count},
                        std::make_unique<Part>(Part{nn::FusedValueNets(nets, precision_), {}}))
               .first;
    }
    return *it->second;
  }

  // The gradients of nets [first, first + count) through `fused` (which holds exactly those, or
  // the whole set when first is 0).
  void values_gradient_of(nn::FusedValueNets& fused, ValueScratch& sc, int first, int count,
                          const Mat<float>& x, const ValueGradient& loss) {
    const int n = static_cast<int>(x.cols());
    std::vector<std::span<float>> grads;
    for (int s = first; s < first + count; ++s) grads.push_back((*values_)[s].grads());
    sc.dv.resize(size_t(count) * std::min(n, chunk_));
    for (int begin = 0; begin < n; begin += chunk_) {
      const int len = std::min(chunk_, n - begin);
      const float* v = fused.forward(x.data() + size_t(begin) * x.rows(), len, count);
      for (int k = 0; k < count; ++k) {
        sc.pred = Eigen::Map<const Vec<float>>(v + size_t(k) * len, len);
        loss(first + k, sc.pred, sc.d_v);
        std::copy(sc.d_v.data(), sc.d_v.data() + len, sc.dv.data() + size_t(k) * len);
      }
      fused.backward(sc.dv.data(), grads, begin > 0);
    }
  }

  static std::vector<const nn::Mlp<float>*> pointers(const std::vector<nn::Mlp<float>>& v) {
    std::vector<const nn::Mlp<float>*> p;
    for (const auto& m : v) p.push_back(&m);
    return p;
  }
  nn::DnnlMlp& pick(PolicyNet net) { return net == PolicyNet::kOld ? fast_old_ : fast_policy_; }

  int chunk_;
  nn::Mlp<float>*policy_, *old_;
  std::vector<nn::Mlp<float>>* values_;
  nn::Precision precision_;
  nn::DnnlMlp fast_policy_, fast_old_;
  nn::FusedValueNets fast_values_;
  Mat<float> out_[2], d_out_[2];  // per policy net: kCurrent, kOld
  nn::DnnlMlp::Activations retained_[2];
  ValueScratch whole_scratch_;
  std::mutex parts_mutex_;
  std::map<std::pair<int, int>, std::unique_ptr<Part>> parts_;
};

}  // namespace

std::unique_ptr<NetworkBackend> make_network_backend(const TrainConfig& config,
                                                     nn::Mlp<float>* policy,
                                                     nn::Mlp<float>* old_policy,
                                                     std::vector<nn::Mlp<float>>* values) {
  if (config.matmul == "eigen") return std::make_unique<EigenBackend>(policy, old_policy, values);
  return std::make_unique<DnnlBackend>(config, nn::resolve_precision(config.precision), policy,
                                       old_policy, values);
}

}  // namespace copo::learner
