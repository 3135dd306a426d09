#include <cstdio>
#include <filesystem>

#include <png.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/mujoco/offscreen_renderer.hpp"

namespace omniwbc {

void writePng(const std::string& path, const unsigned char* rgb, int width, int height) {
  const std::string tmp = path + ".partial";
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&image, tmp.c_str(), 0, rgb, width * 3, nullptr)) {
    std::remove(tmp.c_str());
    throw Error(path, std::string("cannot write the PNG: ") + image.message);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(path, "cannot write the PNG: " + ec.message());
}

}  // namespace omniwbc
