#include "render/image.hpp"

#include <png.h>

#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace magbeads::render {

Image::Image(int w, int h, std::array<std::uint8_t, 4> fill) : width(w), height(h) {
  if (w < 0 || h < 0) throw std::invalid_argument("negative image size");
  rgba.resize(static_cast<std::size_t>(w) * h * 4);
  for (std::size_t i = 0; i < rgba.size(); i += 4) std::memcpy(&rgba[i], fill.data(), 4);
}

void Image::blit(const Image& src, int x, int y) {
  const int xa = std::max(0, x), xb = std::min(width, x + src.width);
  if (xb <= xa) return;
  for (int row = std::max(0, y); row < std::min(height, y + src.height); ++row)
    std::memcpy(at(xa, row), src.at(xa - x, row - y), static_cast<std::size_t>(xb - xa) * 4);
}

namespace {

struct PngSink {
  std::FILE* file = nullptr;
  std::vector<std::uint8_t>* memory = nullptr;
};

void png_write_data(png_structp png, png_bytep data, png_size_t n) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  if (sink->memory)
    sink->memory->insert(sink->memory->end(), data, data + n);
  else if (std::fwrite(data, 1, n, sink->file) != n)
    png_error(png, "write failed");
}

void png_flush_data(png_structp png) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  if (sink->file) std::fflush(sink->file);
}

void png_fail(png_structp png, png_const_charp msg) {
  *static_cast<std::string*>(png_get_error_ptr(png)) = msg;
  png_longjmp(png, 1);
}

// Writes img through libpng's low-level API (for the compression level and the RGBA -> RGB
// filler); returns an empty string or the error.  No C++ objects with destructors live across
// setjmp here.
std::string png_encode(PngSink* sink, const Image* img, bool keep_alpha, int compression, std::string* error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, error, png_fail, nullptr);
  if (!png) return "png_create_write_struct failed";
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return error->empty() ? "libpng error" : *error;
  }
  png_set_write_fn(png, sink, png_write_data, png_flush_data);
  png_set_compression_level(png, compression);
  png_set_filter(png, 0, compression <= 3 ? PNG_FILTER_SUB : PNG_ALL_FILTERS);
  png_set_IHDR(png, info, static_cast<png_uint_32>(img->width), static_cast<png_uint_32>(img->height), 8,
               keep_alpha ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (!keep_alpha) png_set_filler(png, 0, PNG_FILLER_AFTER);  // input has 4 bytes, file has 3
  for (int y = 0; y < img->height; ++y) png_write_row(png, const_cast<png_bytep>(img->at(0, y)));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return {};
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& img, bool keep_alpha, int compression) {
  std::vector<std::uint8_t> out;
  PngSink sink{nullptr, &out};
  std::string error;
  const std::string err = png_encode(&sink, &img, keep_alpha, compression, &error);
  if (!err.empty()) throw ImageError("PNG encoding: " + err);
  return out;
}

void write_png(const std::string& path, const Image& img, bool keep_alpha, int compression) {
  if (img.width <= 0 || img.height <= 0) throw ImageError(path + ": empty image");
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw ImageError(path + ": cannot create " + tmp + ": " + std::strerror(errno));
  PngSink sink{f, nullptr};
  std::string error;
  std::string err = png_encode(&sink, &img, keep_alpha, compression, &error);
  if (std::fclose(f) != 0 && err.empty()) err = std::strerror(errno);
  if (!err.empty()) {
    std::remove(tmp.c_str());
    throw ImageError(path + ": " + err);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw ImageError(path + ": rename failed: " + ec.message());
  }
}

Image read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) throw ImageError(path + ": " + png.message);
  png.format = PNG_FORMAT_RGBA;
  Image img(static_cast<int>(png.width), static_cast<int>(png.height));
  if (!png_image_finish_read(&png, nullptr, img.rgba.data(), 0, nullptr)) {
    std::string msg = png.message;
    png_image_free(&png);
    throw ImageError(path + ": " + msg);
  }
  return img;
}

ImageDiff compare_images(const Image& a, const Image& b, std::array<std::uint8_t, 3> bg) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                                " vs " + std::to_string(b.width) + "x" + std::to_string(b.height));
  ImageDiff d;
  const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
  if (n == 0) return d;
  std::size_t fa = 0, fb = 0;
  double sum = 0.0;
  auto fg = [&](const std::uint8_t* p) {
    for (int c = 0; c < 3; ++c)
      if (std::abs(int(p[c]) - int(bg[c])) > 24) return true;
    return false;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* pa = &a.rgba[i * 4];
    const std::uint8_t* pb = &b.rgba[i * 4];
    fa += fg(pa);
    fb += fg(pb);
    for (int c = 0; c < 3; ++c) {
      const double e = double(pa[c]) - double(pb[c]);
      sum += e * e;
    }
  }
  d.coverage_a = double(fa) / double(n);
  d.coverage_b = double(fb) / double(n);
  d.mse = sum / double(3 * n);
  return d;
}

}  // namespace magbeads::render
