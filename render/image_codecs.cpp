#include "render/image_codecs.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "sim/output_file.hpp"

namespace mite::render {
namespace {

using EncodeFn = bool (*)(const std::string&, const cv::Mat&, std::vector<unsigned char>&);
using ReadFn = void (*)(const std::string&, int, cv::Mat&);
using DecodeFn = void (*)(const std::vector<unsigned char>&, int, cv::Mat&);

struct Module {
  EncodeFn encode = nullptr;
  ReadFn read = nullptr;
  DecodeFn decode = nullptr;
};

// The module's place: where the build put it, else beside the running executable (a copied
// build tree).
std::vector<std::string> candidate_paths() {
  std::vector<std::string> paths = {MITE_IMAGE_CODECS_MODULE};
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) paths.push_back((exe.parent_path() / std::filesystem::path(MITE_IMAGE_CODECS_MODULE).filename()).string());
  return paths;
}

Module load_module() {
  std::string tried;
  for (const std::string& path : candidate_paths()) {
    // Never closed: the module lives as long as the process, like a linked library.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      tried += "\n  " + path + ": " + (why ? why : "not loadable");
      continue;
    }
    Module m;
    m.encode = reinterpret_cast<EncodeFn>(dlsym(handle, "mite_image_codecs_encode"));
    m.read = reinterpret_cast<ReadFn>(dlsym(handle, "mite_image_codecs_read"));
    m.decode = reinterpret_cast<DecodeFn>(dlsym(handle, "mite_image_codecs_decode"));
    if (m.encode && m.read && m.decode) return m;
    tried += "\n  " + path + ": lacks the mite_image_codecs_* entry points";
  }
  throw std::runtime_error("cannot load mite's image-file module (OpenCV imgcodecs); tried:" + tried);
}

const Module& module() {
  static std::once_flag once;
  static Module loaded;
  std::call_once(once, [] { loaded = load_module(); });
  return loaded;
}

}  // namespace

void write_png_file(const std::string& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  bool encoded = false;
  try {
    encoded = module().encode(".png", image, bytes);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("image file '" + path + "': cannot be written: " + e.what());
  }
  if (!encoded) throw std::runtime_error("image file '" + path + "': cannot be written");
  sim::write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

cv::Mat imread_file(const std::string& path, int flags) {
  cv::Mat out;
  module().read(path, flags, out);
  return out;
}

cv::Mat imdecode_bytes(const std::vector<unsigned char>& bytes, int flags) {
  cv::Mat out;
  module().decode(bytes, flags, out);
  return out;
}

}  // namespace mite::render
