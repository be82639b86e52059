#include "imageio/oiio_module.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

namespace gt::io {
namespace {

constexpr const char* kFileName = "gabortrace_oiio.so";

struct Loaded {
  void* handle = nullptr;
  std::string tried;  // "path: why" lines, for the error
};

void tryOpen(Loaded& l, const std::filesystem::path& path) {
  if (l.handle || path.empty()) return;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    l.tried += "\n  " + path.string() + ": no such file";
    return;
  }
  // RTLD_LOCAL: OpenImageIO's symbols stay out of the global scope; RTLD_NODELETE: the
  // module's threads and caches live until exit.
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!h) {
    const char* e = dlerror();
    l.tried += "\n  " + path.string() + ": " + (e ? e : "cannot be loaded");
    return;
  }
  using Abi = int (*)();
  const auto abi = reinterpret_cast<Abi>(dlsym(h, "gabortrace_oiio_abi"));
  const int version = abi ? abi() : -1;
  if (version != kOiioModuleAbi) {
    l.tried += "\n  " + path.string() + ": from another gabortrace build (module interface " +
               (abi ? std::to_string(version) : std::string("unknown")) + ", this one is " +
               std::to_string(kOiioModuleAbi) + ")";
    return;
  }
  l.handle = h;
}

const Loaded& loaded() {
  static const Loaded l = [] {
    Loaded r;
    // An explicit path is the only one tried: a wrong one must not be hidden by a fallback.
    if (const char* env = std::getenv("GABORTRACE_OIIO_MODULE"); env && *env) {
      tryOpen(r, env);
      return r;
    }
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) tryOpen(r, exe.parent_path() / kFileName);
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&oiioModuleSymbol), &info) && info.dli_fname && *info.dli_fname) {
      const std::filesystem::path self = std::filesystem::absolute(info.dli_fname, ec);
      if (!ec && self != exe) tryOpen(r, self.parent_path() / kFileName);
    }
#ifdef GT_OIIO_MODULE_BUILD_PATH
    tryOpen(r, GT_OIIO_MODULE_BUILD_PATH);
#endif
    return r;
  }();
  return l;
}

}  // namespace

void* oiioModuleSymbol(const char* name, const std::string& purpose) {
  const Loaded& l = loaded();
  if (!l.handle)
    throw IoError("gabortrace's OpenImageIO module (" + std::string(kFileName) + ") is needed " + purpose +
                  " but could not be loaded; tried:" + l.tried +
                  "\n(set GABORTRACE_OIIO_MODULE to its path if it was moved)");
  void* s = dlsym(l.handle, name);
  if (!s) throw IoError("gabortrace's OpenImageIO module has no entry point '" + std::string(name) + "'");
  return s;
}

}  // namespace gt::io
