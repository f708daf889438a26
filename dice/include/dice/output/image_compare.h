// Image comparison for `buffy compare` and the scene suite: OpenImageIO's
// ImageBufAlgo::compare with a fail threshold and an allowed percentage of failing pixels,
// plus an optional difference image (absolute difference, scaled so small errors are visible).
#pragma once

#include <string>

namespace dice {

struct CompareOptions {
  float failthresh = 0.02f;   // a pixel fails when a channel differs by more than this
  float failpercent = 0.5f;   // the comparison fails when more than this % of pixels fail
  float warnthresh = 0.004f;  // counted and reported only
  std::string diff_file;      // write the difference image here when not empty
  float diff_scale = 0.0f;    // 0: scale so the largest difference is white (capped at 1000x)
};

struct CompareResult {
  bool ok = false;             // images could be read and compared (false: see error)
  bool pass = false;           // within the thresholds
  std::string error;
  int width = 0, height = 0, channels = 0;
  double psnr = 0;             // dB (infinite when identical)
  double max_error = 0;
  int max_x = 0, max_y = 0, max_c = 0;
  double mean_error = 0;
  double rms_error = 0;
  long long fail_pixels = 0;
  long long warn_pixels = 0;
  double fail_percent = 0;
  bool diff_written = false;
};

// Reads both files, compares them. Different sizes or channel counts, unreadable files: ok =
// false with a message naming the file. Never throws.
CompareResult compare_images(const std::string& a, const std::string& b,
                             const CompareOptions& options);

}  // namespace dice
