#pragma once
// Image files (PNG, and whatever else OpenCV's imgcodecs decodes) through a module loaded on
// first use. OpenCV's imgcodecs links 139 shared libraries (GDAL, GDCM, libheif, ...); loading
// them cost every mite process 0.15-0.3 s of start-up (docs/PERFORMANCE.md), and most runs never
// read or write an image file. Only the module, render/image_codecs_module.cpp, links imgcodecs.
//
// Each function behaves as the cv:: function it names (OpenCV's exceptions pass through), and
// throws std::runtime_error naming the module's path when the module cannot be loaded.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace mite::render {

// cv::imencode(".png", image), written whole to `path` by sim::write_file_atomic (never through
// a link planted there or at its temporary name); std::runtime_error naming the file on failure.
void write_png_file(const std::string& path, const cv::Mat& image);
cv::Mat imread_file(const std::string& path, int flags);                     // cv::imread
cv::Mat imdecode_bytes(const std::vector<unsigned char>& bytes, int flags);  // cv::imdecode

}  // namespace mite::render
