#pragma once
// An MP4 of a run: one top-down frame per call to add_frame(), kept as PNGs in a temporary
// folder of its own and encoded by the ffmpeg program (Debian package ffmpeg) in finish().
// The folder is removed when the writer goes away, whether or not finish() succeeded.
#include <filesystem>
#include <string>

#include "sim/render/top_down_renderer.h"
#include "sim/scene.h"

namespace copo::render {

class VideoWriter {
 public:
  // Throws std::runtime_error when ffmpeg cannot be run or the temporary folder not made, so
  // that a run fails before it spends time on frames.
  VideoWriter(std::string out_path, int fps, RenderOptions frame_options);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void add_frame(const sim::Scene& scene);
  // Encodes the frames so far (H.264, yuv420p: plays everywhere); throws std::runtime_error with
  // ffmpeg's own messages when it fails.
  void finish();
  int frames() const { return frames_; }

 private:
  std::string out_path_;
  int fps_;
  RenderOptions frame_options_;
  std::filesystem::path frame_dir_;
  int frames_ = 0;
};

}  // namespace copo::render
