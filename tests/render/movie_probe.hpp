// Reopens an MP4 with libavformat: frame count, size, codec (render tests).
#pragma once

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <stdexcept>
#include <string>

namespace magbeads::render {
namespace {

struct MovieInfo {
  long frames = 0;
  int width = 0, height = 0;
  AVCodecID codec = AV_CODEC_ID_NONE;
};

MovieInfo probe(const std::string& path) {
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) < 0) throw std::runtime_error("cannot open " + path);
  avformat_find_stream_info(fmt, nullptr);
  const int si = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  MovieInfo info;
  if (si >= 0) {
    const AVCodecParameters* par = fmt->streams[si]->codecpar;
    info.width = par->width;
    info.height = par->height;
    info.codec = par->codec_id;
    AVPacket* pkt = av_packet_alloc();
    while (av_read_frame(fmt, pkt) >= 0) {
      if (pkt->stream_index == si) ++info.frames;
      av_packet_unref(pkt);
    }
    av_packet_free(&pkt);
  }
  avformat_close_input(&fmt);
  return info;
}

}  // namespace
}  // namespace magbeads::render
