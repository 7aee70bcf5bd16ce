// RGB8 PNG files through libpng's simplified API; written to `<path>.tmp` and renamed.
#include <png.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "dem/io/outputs.hpp"
#include "dem/io/pictures.hpp"

namespace dem {

void write_png(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * image.height)
    throw std::invalid_argument("write_png " + path + ": image size does not match its pixels");
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  const std::string tmp = path + ".tmp";
  if (!png_image_write_to_file(&png, tmp.c_str(), 0, image.rgb.data(), 0, nullptr)) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + png.message);
  }
  mark_png(tmp);  // this program's picture (outputs.hpp)
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

Image read_png(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw std::runtime_error("cannot read " + path + ": " + png.message);
  png.format = PNG_FORMAT_RGB;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr))
    throw std::runtime_error("cannot decode " + path + ": " + png.message);
  return image;
}

}  // namespace dem
