#include "findpath/media/png.hpp"

#include "findpath/io/output.hpp"

#include <png.h>

#include <cstdio>
#include <memory>

namespace findpath {

namespace {

struct File {
  std::FILE* f;
  ~File() {
    if (f) std::fclose(f);
  }
};

}  // namespace

void writePng(const std::filesystem::path& file, const Image& image, int level) {
  AtomicFile part(file);
  {
    File out{std::fopen(part.temp().c_str(), "wb")};
    if (!out.f) throw MediaError(file.string() + ": cannot be written");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info) throw MediaError(file.string() + ": libpng cannot start");
    if (setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, &info);
      throw MediaError(file.string() + ": writing the PNG failed (disk full?)");
    }
    png_init_io(png, out.f);
    png_set_compression_level(png, level);
    png_set_filter(png, 0, level <= 2 ? PNG_FILTER_SUB : PNG_ALL_FILTERS);
    png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y) {
      png_write_row(
          png, const_cast<png_bytep>(image.rgb.data() + static_cast<size_t>(y) * image.width * 3));
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::fflush(out.f) != 0) throw MediaError(file.string() + ": writing failed (disk full?)");
  }
  part.commit();
}

Image readPng(const std::filesystem::path& file) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, file.c_str())) {
    throw MediaError(file.string() + ": not a readable PNG (" + img.message + ")");
  }
  img.format = PNG_FORMAT_RGB;
  Image out{static_cast<int>(img.width), static_cast<int>(img.height), {}};
  out.rgb.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, out.rgb.data(), 0, nullptr)) {
    throw MediaError(file.string() + ": cannot decode (" + img.message + ")");
  }
  return out;
}

}  // namespace findpath
