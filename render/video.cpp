// Design note: the libav pipeline (after FFmpeg's doc/examples/mux.c and encode_video.c).
// RGBA image -> rgba_to_yuv420p -> yuv420p AVFrame -> avcodec_send_frame / receive_packet ->
// av_interleaved_write_frame into an "mp4" muxer.  close() sends a null frame and drains the
// encoder before av_write_trailer (otherwise the last frames, held for lookahead, are lost).
#include "render/video.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

#include <time.h>
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

namespace magbeads::render {

namespace {

// CPU time of the calling thread [ms].
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

std::string av_error(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_make_error_string(buf, sizeof buf, err);
  return buf;
}

}  // namespace

void rgba_to_yuv420p(const Image& img, std::uint8_t* y, int y_stride, std::uint8_t* u, int u_stride, std::uint8_t* v,
                     int v_stride) {
  // BT.601, limited range, in 8-bit fixed point (the coefficients times 256):
  //   Y = 16 + (66 R + 129 G + 25 B) / 256,  U = 128 + (-38 R - 74 G + 112 B) / 256,
  //   V = 128 + (112 R - 94 G - 18 B) / 256;  U and V of the 2 x 2 block's summed colour / 4.
  // Plain loops over a row that the compiler vectorises: luma of each row, then the chroma of
  // each pair of rows; 1.7-1.8 ms of CPU a 1080p frame where libswscale took 5.6-5.8
  // (render_bench).
  const int w = img.width, h = img.height;
  for (int r = 0; r < h; ++r) {
    const std::uint8_t* p = img.rgba.data() + static_cast<std::size_t>(r) * w * 4;
    std::uint8_t* yr = y + static_cast<std::size_t>(r) * y_stride;
    for (int c = 0; c < w; ++c)
      yr[c] = static_cast<std::uint8_t>(((66 * p[4 * c] + 129 * p[4 * c + 1] + 25 * p[4 * c + 2] + 128) >> 8) + 16);
  }
  for (int r = 0; r + 1 < h; r += 2) {
    const std::uint8_t* p0 = img.rgba.data() + static_cast<std::size_t>(r) * w * 4;
    const std::uint8_t* p1 = p0 + static_cast<std::size_t>(w) * 4;
    std::uint8_t* ur = u + static_cast<std::size_t>(r / 2) * u_stride;
    std::uint8_t* vr = v + static_cast<std::size_t>(r / 2) * v_stride;
    for (int c = 0; c < w / 2; ++c) {
      const int R = p0[8 * c] + p0[8 * c + 4] + p1[8 * c] + p1[8 * c + 4];
      const int G = p0[8 * c + 1] + p0[8 * c + 5] + p1[8 * c + 1] + p1[8 * c + 5];
      const int B = p0[8 * c + 2] + p0[8 * c + 6] + p1[8 * c + 2] + p1[8 * c + 6];
      ur[c] = static_cast<std::uint8_t>(((-38 * R - 74 * G + 112 * B + 512) >> 10) + 128);
      vr[c] = static_cast<std::uint8_t>(((112 * R - 94 * G - 18 * B + 512) >> 10) + 128);
    }
  }
}

bool have_libx264() { return avcodec_find_encoder_by_name("libx264") != nullptr; }

struct VideoWriter::Impl {
  std::string path, tmp, codec_name, preset = "veryfast", tune, requested;
  bool b_frames = true;
  int threads = 0;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* enc = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  int w = 0, h = 0;
  long count = 0;
  double convert_ms = 0.0;
  bool open = false;

  [[noreturn]] void fail(const std::string& what, int err) {
    throw VideoError(path + ": " + what + (err ? ": " + av_error(err) : std::string()));
  }

  void free_all() {
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&enc);
    if (fmt) {
      if (!(fmt->oformat->flags & AVFMT_NOFILE) && fmt->pb) avio_closep(&fmt->pb);
      avformat_free_context(fmt);
    }
    fmt = nullptr;
    stream = nullptr;
  }

  // Sends f (nullptr = flush) and writes every packet the encoder returns.
  void encode(AVFrame* f) {
    int err = avcodec_send_frame(enc, f);
    if (err < 0) fail("avcodec_send_frame", err);
    for (;;) {
      err = avcodec_receive_packet(enc, packet);
      if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
      if (err < 0) fail("avcodec_receive_packet", err);
      av_packet_rescale_ts(packet, enc->time_base, stream->time_base);
      packet->stream_index = stream->index;
      err = av_interleaved_write_frame(fmt, packet);  // takes the packet's reference
      if (err < 0) fail("av_interleaved_write_frame", err);
    }
  }
};

VideoWriter::VideoWriter() : impl_(std::make_unique<Impl>()) {}

VideoWriter::~VideoWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    std::cerr << "magbeads: error finishing movie: " << e.what() << "\n";
  }
}

void VideoWriter::set_codec(const std::string& name) { impl_->requested = name; }
void VideoWriter::set_preset(const std::string& preset) { impl_->preset = preset; }
void VideoWriter::set_b_frames(bool allow) { impl_->b_frames = allow; }
void VideoWriter::set_tune(const std::string& tune) { impl_->tune = tune; }
void VideoWriter::set_threads(int threads) { impl_->threads = std::max(0, threads); }
bool VideoWriter::is_open() const { return impl_->open; }
long VideoWriter::frames() const { return impl_->count; }
double VideoWriter::convert_ms() const { return impl_->convert_ms; }
std::string VideoWriter::codec() const { return impl_->codec_name; }

void VideoWriter::open(const std::string& path, int w, int h, double fps, int quality) {
  Impl& m = *impl_;
  if (m.open) close();
  m.path = path;
  m.tmp = path + ".part";
  m.count = 0;
  m.convert_ms = 0.0;
  if (w <= 0 || h <= 0 || w % 2 || h % 2)
    throw VideoError(path + ": movie frames must have even, positive width and height (yuv420p), got " +
                     std::to_string(w) + "x" + std::to_string(h));
  if (!(fps > 0.0)) throw VideoError(path + ": fps must be positive");
  m.w = w;
  m.h = h;

  // Encoder: libx264 unless told otherwise; mpeg4 when libx264 is absent.
  const std::string want = m.requested.empty() ? "libx264" : m.requested;
  const AVCodec* codec = avcodec_find_encoder_by_name(want.c_str());
  if (!codec && want == "libx264") {
    std::cerr << "magbeads: warning: libavcodec has no libx264 encoder; " << path
              << " is written as MPEG-4 Part 2 (mpeg4) instead of H.264\n";
    codec = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
  }
  if (!codec) throw VideoError(path + ": no encoder '" + want + "' in this libavcodec");
  m.codec_name = codec->name;
  // libx264 prints its settings and statistics at the default level; keep warnings only.
  if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_WARNING);

  int err = avformat_alloc_output_context2(&m.fmt, nullptr, "mp4", m.tmp.c_str());
  if (err < 0 || !m.fmt) m.fail("avformat_alloc_output_context2", err);
  try {
    m.stream = avformat_new_stream(m.fmt, nullptr);
    if (!m.stream) m.fail("avformat_new_stream", 0);
    m.enc = avcodec_alloc_context3(codec);
    if (!m.enc) m.fail("avcodec_alloc_context3", 0);
    const AVRational rate = av_d2q(fps, 100000);
    m.enc->width = w;
    m.enc->height = h;
    m.enc->time_base = av_inv_q(rate);
    m.enc->framerate = rate;
    m.enc->pix_fmt = AV_PIX_FMT_YUV420P;
    m.enc->gop_size = std::max(1, static_cast<int>(fps * 2));
    m.enc->thread_count = m.threads;
    m.stream->time_base = m.enc->time_base;
    if (m.codec_name == "libx264") {
      av_opt_set(m.enc->priv_data, "preset", m.preset.c_str(), 0);
      if (!m.tune.empty()) av_opt_set(m.enc->priv_data, "tune", m.tune.c_str(), 0);
      av_opt_set_double(m.enc->priv_data, "crf", std::clamp(quality, 0, 51), 0);
      if (!m.b_frames) m.enc->max_b_frames = 0;
    } else {
      // CRF 0..51 -> qscale 2..31 (mpeg4 quantiser; 23 -> about 6).
      const int q = std::clamp(2 + quality * 29 / 51 / 2, 2, 31);
      m.enc->flags |= AV_CODEC_FLAG_QSCALE;
      m.enc->global_quality = FF_QP2LAMBDA * q;
      m.enc->max_b_frames = 0;
    }
    if (m.fmt->oformat->flags & AVFMT_GLOBALHEADER) m.enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    err = avcodec_open2(m.enc, codec, nullptr);
    if (err < 0) m.fail("avcodec_open2(" + m.codec_name + ")", err);
    err = avcodec_parameters_from_context(m.stream->codecpar, m.enc);
    if (err < 0) m.fail("avcodec_parameters_from_context", err);
    m.stream->avg_frame_rate = rate;

    m.frame = av_frame_alloc();
    m.packet = av_packet_alloc();
    if (!m.frame || !m.packet) m.fail("out of memory", 0);
    m.frame->format = AV_PIX_FMT_YUV420P;
    m.frame->width = w;
    m.frame->height = h;
    err = av_frame_get_buffer(m.frame, 0);
    if (err < 0) m.fail("av_frame_get_buffer", err);

    err = avio_open(&m.fmt->pb, m.tmp.c_str(), AVIO_FLAG_WRITE);
    if (err < 0) m.fail("cannot create " + m.tmp, err);
    err = avformat_write_header(m.fmt, nullptr);
    if (err < 0) m.fail("avformat_write_header", err);
  } catch (...) {
    m.free_all();
    std::remove(m.tmp.c_str());
    throw;
  }
  m.open = true;
}

void VideoWriter::add_frame(const Image& img) {
  Impl& m = *impl_;
  if (!m.open) throw VideoError("VideoWriter::add_frame before open()");
  if (img.width != m.w || img.height != m.h)
    throw VideoError(m.path + ": frame is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                     ", movie is " + std::to_string(m.w) + "x" + std::to_string(m.h));
  int err = av_frame_make_writable(m.frame);
  if (err < 0) m.fail("av_frame_make_writable", err);
  const double t0 = thread_cpu_ms();
  rgba_to_yuv420p(img, m.frame->data[0], m.frame->linesize[0], m.frame->data[1], m.frame->linesize[1], m.frame->data[2],
                  m.frame->linesize[2]);  // Image rows are top-down already
  m.convert_ms += thread_cpu_ms() - t0;
  m.frame->pts = m.count++;
  m.encode(m.frame);
}

void VideoWriter::close() {
  Impl& m = *impl_;
  if (!m.open) return;
  m.open = false;
  std::string error;
  try {
    m.encode(nullptr);
    const int err = av_write_trailer(m.fmt);
    if (err < 0) m.fail("av_write_trailer", err);
  } catch (const VideoError& e) {
    error = e.what();
  }
  m.free_all();
  if (!error.empty()) throw VideoError(error);
  std::error_code ec;
  std::filesystem::rename(m.tmp, m.path, ec);
  if (ec) throw VideoError(m.path + ": rename from " + m.tmp + " failed: " + ec.message());
}

void concat_mp4(const std::vector<std::string>& parts, const std::string& path) {
  if (parts.empty()) throw VideoError(path + ": no movie segments to join");
  const std::string tmp = path + ".part";
  AVFormatContext* out = nullptr;
  AVFormatContext* in = nullptr;
  AVPacket* pkt = av_packet_alloc();
  auto fail = [&](const std::string& what, int err) {
    char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
    if (err < 0) av_strerror(err, buf, sizeof buf);
    throw VideoError(what + (err < 0 ? std::string(": ") + buf : std::string()));
  };
  try {
    if (!pkt) fail(path + ": out of memory", 0);
    int err = avformat_alloc_output_context2(&out, nullptr, "mp4", tmp.c_str());
    if (err < 0 || !out) fail(path + ": avformat_alloc_output_context2", err);
    AVStream* os = nullptr;
    std::int64_t offset = 0;  // in os->time_base: where the next segment starts
    for (const std::string& part : parts) {
      err = avformat_open_input(&in, part.c_str(), nullptr, nullptr);
      if (err < 0) fail(part + ": cannot open movie segment", err);
      err = avformat_find_stream_info(in, nullptr);
      if (err < 0 || in->nb_streams != 1) fail(part + ": not a one-stream movie segment", err);
      const AVStream* is = in->streams[0];
      const AVCodecParameters* cp = is->codecpar;
      if (!os) {
        os = avformat_new_stream(out, nullptr);
        if (!os) fail(path + ": avformat_new_stream", 0);
        err = avcodec_parameters_copy(os->codecpar, cp);
        if (err < 0) fail(path + ": avcodec_parameters_copy", err);
        os->codecpar->codec_tag = 0;
        os->time_base = is->time_base;
        os->avg_frame_rate = is->avg_frame_rate;
        err = avio_open(&out->pb, tmp.c_str(), AVIO_FLAG_WRITE);
        if (err < 0) fail("cannot create " + tmp, err);
        err = avformat_write_header(out, nullptr);
        if (err < 0) fail(path + ": avformat_write_header", err);
      } else {
        const AVCodecParameters* op = os->codecpar;
        if (cp->codec_id != op->codec_id || cp->width != op->width || cp->height != op->height ||
            cp->extradata_size != op->extradata_size ||
            (cp->extradata_size > 0 && std::memcmp(cp->extradata, op->extradata, cp->extradata_size) != 0))
          fail(part + ": segment does not match the first one (codec, size or stream headers differ)", 0);
      }
      std::int64_t end = offset;
      while ((err = av_read_frame(in, pkt)) >= 0) {
        av_packet_rescale_ts(pkt, is->time_base, os->time_base);
        if (pkt->pts != AV_NOPTS_VALUE) pkt->pts += offset;
        if (pkt->dts != AV_NOPTS_VALUE) pkt->dts += offset;
        const std::int64_t stop = (pkt->pts != AV_NOPTS_VALUE ? pkt->pts : pkt->dts) + pkt->duration;
        end = std::max(end, stop);
        pkt->stream_index = 0;
        pkt->pos = -1;
        err = av_interleaved_write_frame(out, pkt);
        if (err < 0) fail(path + ": writing " + part, err);
      }
      if (err != AVERROR_EOF) fail(part + ": reading", err);
      offset = end;
      avformat_close_input(&in);
    }
    err = av_write_trailer(out);
    if (err < 0) fail(path + ": av_write_trailer", err);
  } catch (...) {
    if (in) avformat_close_input(&in);
    if (out) {
      if (out->pb) avio_closep(&out->pb);
      avformat_free_context(out);
    }
    av_packet_free(&pkt);
    std::remove(tmp.c_str());
    throw;
  }
  avio_closep(&out->pb);
  avformat_free_context(out);
  av_packet_free(&pkt);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw VideoError(path + ": rename from " + tmp + " failed: " + ec.message());
}

}  // namespace magbeads::render
