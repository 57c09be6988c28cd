#pragma once
// H.264 MP4 files through libavcodec / libavformat, and reading back what one holds.
#include <filesystem>
#include <memory>

#include "render/image.h"

namespace ihm::render {

class VideoWriter {
 public:
  // Opens `file` for frames of width × height (both even) at `fps`. Throws InputError when the
  // file cannot be written, RenderError when this FFmpeg has no H.264 encoder.
  VideoWriter(const std::filesystem::path& file, int width, int height, int fps);
  ~VideoWriter();  // finishes the file if Finish was not called
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void AddFrame(const RgbImage& frame);
  // Flushes the encoder and writes the MP4 index; the file is complete after it.
  void Finish();
  int frames() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int frames_ = 0;
  bool finished_ = false;
};

struct VideoInfo {
  int frames = 0;  // decoded, not as the container claims
  int width = 0;
  int height = 0;
  double fps = 0.0;
  std::string codec;
};
// Decodes every frame of a video file. Throws InputError when it cannot be opened or decoded.
VideoInfo ProbeVideo(const std::filesystem::path& file);

}  // namespace ihm::render
