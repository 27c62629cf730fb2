// MP4 movies from RGBA images: H.264 (libx264, yuv420p, CRF) or, when libx264 is missing,
// libavcodec's own MPEG-4 Part 2.  No libav type appears here.
#pragma once

#include "render/image.hpp"

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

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
  /// x264 tuning before open() (default none; "zerolatency" encodes each frame within
  /// add_frame() on sliced threads, with no lookahead; ignored by mpeg4).
  void set_tune(const std::string& tune);
  /// Encoder threads before open(): 0 (default) lets libx264 choose (frame threads that encode
  /// after add_frame() returns), 1 encodes within add_frame().
  void set_threads(int threads);
  /// Allows B-frames (the encoder's default) or not, before open().  Movies that are
  /// concatenated (concat_mp4) need none: then decoding and presentation order agree.
  void set_b_frames(bool allow);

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
  /// CPU time spent converting RGBA to yuv420p (sws_scale) since open() [ms], for benchmarks.
  double convert_ms() const;
  /// Encoder in use ("libx264" or "mpeg4"), empty before open().
  std::string codec() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Converts an RGBA image (even width and height, rows top-down) to planar yuv420p, BT.601
/// limited range (what libswscale does by default for yuv420p, and what players assume for
/// H.264 without colour metadata): Y per pixel, U and V from the mean colour of each 2 x 2
/// block.  Exposed for tests.
void rgba_to_yuv420p(const Image& img, std::uint8_t* y, int y_stride, std::uint8_t* u, int u_stride, std::uint8_t* v,
                     int v_stride);

/// True when this libavcodec has the libx264 encoder.
bool have_libx264();

/// Joins MP4 movies of the same codec, size and frame rate, written without B-frames, into
/// one at path (stream copy, no re-encoding; written to path + ".part" and renamed).
/// Throws VideoError naming the file that cannot be read or does not match the first.
void concat_mp4(const std::vector<std::string>& parts, const std::string& path);

}  // namespace magbeads::render
