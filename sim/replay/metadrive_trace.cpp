#include "sim/replay/metadrive_trace.h"

#include <zlib.h>

#include <cerrno>
#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace copo::sim::replay {
namespace {

// Lines of a plain or gzipped text file (zlib reads both).
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path), file_(gzopen(path.c_str(), "rb")) {
    if (!file_) throw std::runtime_error(path + ": cannot open");
  }
  ~LineReader() { gzclose(file_); }
  bool next(std::string& line) {
    line.clear();
    char buf[1 << 16];
    while (gzgets(file_, buf, sizeof buf)) {
      line += buf;
      if (!line.empty() && line.back() == '\n') {
        line.pop_back();
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return true;
      }
    }
    int err = 0;
    gzerror(file_, &err);
    if (err != Z_OK && err != Z_STREAM_END) throw std::runtime_error(path_ + ": read error");
    return !line.empty();
  }

 private:
  std::string path_;
  gzFile file_;
};

void split(const std::string& line, std::vector<std::string>& out) {
  out.clear();
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    out.push_back(
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return;
    start = comma + 1;
  }
}

}  // namespace

Trace read_trace(const std::string& path) {
  LineReader in(path);
  std::string line;
  if (!in.next(line)) throw std::runtime_error(path + ": empty file");
  std::vector<std::string> header, f;
  split(line, header);
  std::map<std::string, int> col;
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = static_cast<int>(i);
  auto need = [&](const char* name) {
    auto it = col.find(name);
    if (it == col.end()) throw std::runtime_error(path + ": no column '" + name + "'");
    return it->second;
  };
  const int c_step = need("step"), c_agent = need("agent"), c_x = need("x"), c_y = need("y"),
            c_heading = need("heading"), c_speed = need("speed_kmh"), c_steering = need("steering"),
            c_as = need("act_steering"), c_at = need("act_throttle"), c_done = need("done"),
            c_cv = need("crash_vehicle"), c_co = need("crash_object"),
            c_cb = need("crash_building"), c_out = need("out_of_road"),
            c_arrive = need("arrive_dest"), c_max = need("max_step"), c_obs_len = need("obs_len");
  const auto obs0 = col.find("obs_0");
  const auto c_engine = col.find("max_engine_force"), c_brake = col.find("max_brake_force");
  Trace t;
  long line_no = 1;
  while (in.next(line)) {
    ++line_no;
    split(line, f);
    if (f.size() != header.size())
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " +
                               std::to_string(f.size()) + " fields, the header has " +
                               std::to_string(header.size()));
    auto num = [&](int c) {
      const std::string& v = f[c];
      char* end = nullptr;
      errno = 0;
      const double d = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0')
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": column '" + header[c] +
                                 "' is not a number: '" + v + "'");
      return d;
    };
    auto flag = [&](int c) { return !f[c].empty() && num(c) != 0.0; };
    TraceRow r;
    r.step = static_cast<int>(num(c_step));
    if (r.step < 0 || (!t.rows.empty() && r.step < t.rows.back().step))
      throw std::runtime_error(path + ":" + std::to_string(line_no) +
                               ": steps must start at 0 and not decrease");
    r.agent = f[c_agent];
    r.x = num(c_x);
    r.y = num(c_y);
    r.heading = num(c_heading);
    r.speed_kmh = num(c_speed);
    r.steering = num(c_steering);
    r.has_action = !f[c_as].empty() && !f[c_at].empty();
    if (r.has_action) {
      r.act_steering = static_cast<float>(num(c_as));
      r.act_throttle = static_cast<float>(num(c_at));
    }
    r.done = flag(c_done);
    r.crash_vehicle = flag(c_cv);
    r.crash_object = flag(c_co);
    r.crash_building = flag(c_cb);
    r.out_of_road = flag(c_out);
    r.arrive_dest = flag(c_arrive);
    r.max_step = flag(c_max);
    if (c_engine != col.end() && !f[c_engine->second].empty())
      r.max_engine_force = num(c_engine->second);
    if (c_brake != col.end() && !f[c_brake->second].empty())
      r.max_brake_force = num(c_brake->second);
    const int n = static_cast<int>(num(c_obs_len));
    if (n > 0) {
      if (obs0 == col.end() || obs0->second + n > static_cast<int>(f.size()))
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": obs_len " +
                                 std::to_string(n) + " but not as many obs_ columns");
      r.obs.resize(n);
      for (int k = 0; k < n; ++k) r.obs[k] = static_cast<float>(num(obs0->second + k));
    }
    if (r.step >= static_cast<int>(t.by_step.size())) t.by_step.resize(r.step + 1);
    t.by_step[r.step].push_back(static_cast<int>(t.rows.size()));
    t.last_step = r.step;
    t.rows.push_back(std::move(r));
  }
  if (t.rows.empty() || t.rows.front().step != 0)
    throw std::runtime_error(path + ": no step-0 rows (the poses after reset)");
  return t;
}

}  // namespace copo::sim::replay
