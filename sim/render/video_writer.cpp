#include "sim/render/video_writer.h"

#include <sys/wait.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace copo::render {
namespace {

constexpr const char* kFramePattern = "frame_%06d.png";

// One word for /bin/sh, whatever characters the path has.
std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

// The exit code of a std::system() call, or -1 when the shell could not run or was killed.
int exit_code(int status) {
  if (status == -1 || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

}  // namespace

VideoWriter::VideoWriter(std::string out_path, int fps, RenderOptions frame_options)
    : out_path_(std::move(out_path)), fps_(fps), frame_options_(frame_options) {
  if (exit_code(std::system("ffmpeg -version >/dev/null 2>&1")) != 0)
    throw std::runtime_error(
        "--video needs the ffmpeg program, which cannot be run here (install the Debian package "
        "ffmpeg, e.g. with deploy/bootstrap.sh)");
  std::string pattern = (std::filesystem::temp_directory_path() / "copo_video_XXXXXX").string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (mkdtemp(buffer.data()) == nullptr)
    throw std::runtime_error("cannot make a temporary folder for the video frames at " + pattern);
  frame_dir_ = buffer.data();
}

VideoWriter::~VideoWriter() {
  std::error_code ignored;  // a destructor must not throw; a leftover folder is only untidy
  std::filesystem::remove_all(frame_dir_, ignored);
}

void VideoWriter::add_frame(const sim::Scene& scene) {
  char name[32];
  std::snprintf(name, sizeof name, kFramePattern, frames_);
  render_scene_png(scene, (frame_dir_ / name).string(), frame_options_);
  ++frames_;
}

void VideoWriter::finish() {
  if (frames_ == 0) throw std::runtime_error("no frames for the video '" + out_path_ + "'");
  const std::filesystem::path log = frame_dir_ / "ffmpeg.log";
  // The pad filter rounds the size up to even numbers, which yuv420p needs.
  const std::string command =
      "ffmpeg -nostdin -hide_banner -loglevel error -y -framerate " + std::to_string(fps_) +
      " -i " + shell_quoted((frame_dir_ / kFramePattern).string()) +
      " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p " +
      shell_quoted(out_path_) + " 2>" + shell_quoted(log.string());
  const int code = exit_code(std::system(command.c_str()));
  if (code != 0)
    throw std::runtime_error("ffmpeg failed (exit code " + std::to_string(code) + ") writing '" +
                             out_path_ + "': " + read_text(log));
}

}  // namespace copo::render
