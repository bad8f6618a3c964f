#pragma once
// H.264 in MP4 through libavcodec/libavformat. The file is written under a temporary name
// beside the target and renamed by finish(); destroying an unfinished encoder removes it, so
// a failed render never leaves a broken video.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace hosm::app {

class VideoEncoder {
 public:
  /// width and height must be even (yuv420p). Throws std::runtime_error when no H.264
  /// encoder is available or the file cannot be opened.
  VideoEncoder(const std::filesystem::path& path, int width, int height, int fps);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// One frame of packed RGB24, rows bottom-up as glReadPixels/mjr_readPixels return them.
  void add_frame(const std::uint8_t* rgb_bottom_up);
  /// Flushes the encoder, writes the trailer and renames the file into place.
  void finish();
  [[nodiscard]] long frames() const noexcept;
  /// Name of the encoder in use ("libx264").
  [[nodiscard]] std::string codec_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hosm::app
