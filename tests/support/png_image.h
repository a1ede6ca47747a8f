/*
 * png_image.h -- a PNG read back with cairo for the picture tests
 * (test_render.cpp, test_plot.cpp): its size and its pixels as 0xRRGGBB.
 * C++ test code only.
 */
#ifndef TDVT_PNG_IMAGE_H
#define TDVT_PNG_IMAGE_H

#include <cstdint>
#include <string>
#include <vector>

namespace tdvt {

struct png_image {
  int width = 0, height = 0;
  std::vector<uint32_t> px; /* row-major, 0xAARRGGBB as cairo stores it */
  /** The pixel at (x, y), row 0 at the top, as 0xRRGGBB. */
  uint32_t at(double x, double y) const {
    return px[size_t(int(y)) * size_t(width) + size_t(int(x))] & 0xffffffu;
  }
};

/** The PNG at path (REQUIREs that cairo reads it). */
png_image load_png(const std::string &path);

} // namespace tdvt

#endif /* TDVT_PNG_IMAGE_H */
