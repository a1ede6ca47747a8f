// png_image.cpp -- a PNG read back with cairo (png_image.h).
#include "png_image.h"

#include <catch2/catch.hpp>

#include <cairo.h>

namespace tdvt {

png_image load_png(const std::string &path) {
  png_image im;
  cairo_surface_t *s = cairo_image_surface_create_from_png(path.c_str());
  REQUIRE(cairo_surface_status(s) == CAIRO_STATUS_SUCCESS);
  im.width = cairo_image_surface_get_width(s);
  im.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char *data = cairo_image_surface_get_data(s);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      im.px.push_back(
          *reinterpret_cast<const uint32_t *>(data + size_t(y) * size_t(stride) + 4 * size_t(x)));
  cairo_surface_destroy(s);
  return im;
}

} // namespace tdvt
