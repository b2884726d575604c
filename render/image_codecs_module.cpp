// The image-file module that render/image_codecs.cpp loads on first use: the only code that
// links OpenCV's imgcodecs. The entry points are looked up by these unmangled names; they are
// C++ functions, so OpenCV's exceptions reach the caller as they would from a direct call.
#include <opencv2/imgcodecs.hpp>

#include <string>
#include <vector>

extern "C" {

__attribute__((visibility("default"))) bool mite_image_codecs_encode(const std::string& extension, const cv::Mat& image,
                                                                     std::vector<unsigned char>& out) {
  return cv::imencode(extension, image, out);
}

__attribute__((visibility("default"))) void mite_image_codecs_read(const std::string& path, int flags, cv::Mat& out) {
  out = cv::imread(path, flags);
}

__attribute__((visibility("default"))) void mite_image_codecs_decode(const std::vector<unsigned char>& bytes, int flags,
                                                                     cv::Mat& out) {
  out = cv::imdecode(bytes, flags);
}

}  // extern "C"
