// MP4 movies from RGBA images: H.264 (libx264, yuv420p, CRF) or, when libx264 is missing,
// libavcodec's own MPEG-4 Part 2.  No libav type appears here.
#pragma once

#include "render/image.hpp"

#include <memory>
#include <stdexcept>
#include <string>

namespace magbeads::render {

/// Error from the video encoder or muxer; what() names the file and the libav message.
struct VideoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes an MP4 to `path + ".part"` and renames it to path on close().  The destructor
/// closes, so a run that stops on an exception still leaves a finalised, playable movie.
class VideoWriter {
 public:
  VideoWriter();
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Chooses the encoder before open(): "libx264" (default), "mpeg4", or "" for the default.
  void set_codec(const std::string& name);
  /// x264 speed preset before open() (default "veryfast"; ignored by mpeg4).
  void set_preset(const std::string& preset);

  /// Starts a movie of w x h frames (both even, else VideoError) at fps frames per second of
  /// movie time; quality is the H.264 CRF (0-51, lower is better; mapped to a qscale for mpeg4).
  void open(const std::string& path, int w, int h, double fps, int quality);
  /// Appends one frame (its size must match open()).
  void add_frame(const Image& img);
  /// Flushes the encoder, writes the trailer and renames the file into place.  Idempotent.
  void close();

  /// True between open() and close().
  bool is_open() const;
  /// Frames added so far.
  long frames() const;
  /// Encoder in use ("libx264" or "mpeg4"), empty before open().
  std::string codec() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// True when this libavcodec has the libx264 encoder.
bool have_libx264();

}  // namespace magbeads::render
