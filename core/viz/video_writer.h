// An MP4 (H.264) of rendered frames, through Debian's libavcodec/libavformat: what a developer
// watches to see why a run failed. One owner of the encoder; not copyable.
#pragma once

#include <memory>
#include <string>

#include "core/common/expected.h"
#include "core/viz/picture.h"

namespace restock {

class VideoWriter {
 public:
  /// Opens `path` for frames of width x height (both even) at `fps`; errors name the path and
  /// what libav refused.
  static Expected<std::unique_ptr<VideoWriter>> Open(const std::string& path, int width, int height, int fps);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends one frame; it must have the size the writer was opened with.
  Status Add(const Image& frame);
  /// Flushes the encoder and writes the file's index; later Adds fail. Also done by the destructor.
  Status Close();
  int frames() const { return frames_; }

 private:
  struct Codec;
  VideoWriter() = default;
  std::unique_ptr<Codec> codec_;
  std::string path_;
  int width_ = 0, height_ = 0, frames_ = 0;
};

}  // namespace restock
