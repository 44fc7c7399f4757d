#include "base/oiio_plugin.h"

#include <dlfcn.h>
#include <sys/stat.h>

#include <atomic>
#include <cstdlib>
#include <mutex>

#include "base/error.h"

namespace morpho {
namespace {

struct Loaded {
  const OiioApi* api = nullptr;
  std::string error;  // why it could not be loaded
};

std::atomic<bool> g_loaded{false};

bool is_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// The folder of the file this function's code lies in (the module or an executable).
std::string core_folder() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&core_folder), &info) == 0 || info.dli_fname == nullptr) return {};
  const std::string file = info.dli_fname;
  const size_t slash = file.rfind('/');
  return slash == std::string::npos ? std::string() : file.substr(0, slash);
}

Loaded load() {
  Loaded out;
  std::string path;
  if (const char* env = std::getenv("MORPHO_OIIO_PLUGIN"); env != nullptr && *env != '\0') {
    path = env;
  } else {
    const std::string folder = core_folder();
    const std::string beside = folder.empty() ? std::string() : folder + "/" + kOiioPluginName;
    // Not beside the core: by name (already loaded by a test executable, or its RUNPATH).
    path = !beside.empty() && is_file(beside) ? beside : std::string(kOiioPluginName);
    if (path == kOiioPluginName && !beside.empty()) out.error = "not in " + folder + "; ";
  }
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = ::dlerror();
    out.error += "cannot load " + path + ": " + (why ? why : "unknown error");
    return out;
  }
  using Entry = const OiioApi* (*)();
  auto entry = reinterpret_cast<Entry>(::dlsym(handle, "morpho_oiio_api"));
  const OiioApi* api = entry ? entry() : nullptr;
  if (api == nullptr) {
    out.error = path + " has no morpho_oiio_api: it is not Morpho's OpenImageIO plugin";
  } else if (api->version != kOiioApiVersion || api->size != sizeof(OiioApi)) {
    out.error = path + " is from another Morpho build (plugin interface " + std::to_string(api->version) + ", this core's " +
                std::to_string(kOiioApiVersion) + ")";
  } else {
    out.error.clear();
    out.api = api;
    g_loaded.store(true);
  }
  return out;
}

}  // namespace

const OiioApi& oiio_api(const char* needed_for) {
  static const Loaded loaded = load();  // once per process, thread-safe
  if (loaded.api == nullptr) {
    throw InputError(std::string(needed_for) + " needs Morpho's OpenImageIO plugin (" + kOiioPluginName +
                     ", installed next to morpho_core), which could not be loaded: " + loaded.error +
                     ". Reinstall the add-on built by 'make build' (build/morpho_addon.zip), or set MORPHO_OIIO_PLUGIN "
                     "to the plugin's path");
  }
  return *loaded.api;
}

bool oiio_plugin_loaded() { return g_loaded.load(); }

}  // namespace morpho
