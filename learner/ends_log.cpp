#include "learner/ends_log.h"

#include <filesystem>
#include <stdexcept>

namespace copo::learner {

const char* EndsLog::header() {
  return "iteration,env_steps,source,agents_ended,success,crash,out_of_road,max_step";
}

EndsLog::EndsLog(const std::string& path, bool append) : path_(path) {
  const bool resume = append && std::filesystem::exists(path);
  if (resume) {
    std::ifstream in(path);
    std::string first;
    // An empty file (a run stopped before its first row) is started again.
    if (std::getline(in, first) && first != header())
      throw std::runtime_error(path + ": its columns (" + first + ") are not " + header());
  }
  const bool fresh = !resume || std::filesystem::file_size(path) == 0;
  out_.open(path, fresh ? std::ios::trunc : std::ios::app);
  if (!out_) throw std::runtime_error("cannot write " + path);
  if (fresh) out_ << header() << '\n';
}

void EndsLog::rows(const IterationStats& s) {
  using sim::Termination;
  for (const auto& [source, t] : s.metrics.ended_by_source)
    out_ << s.iteration << ',' << s.env_steps << ',' << source << ',' << t.total() << ','
         << t.count(Termination::kSuccess) << ',' << t.count(Termination::kCrash) << ','
         << t.count(Termination::kOutOfRoad) << ',' << t.count(Termination::kMaxStep) << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write " + path_);
}

}  // namespace copo::learner
