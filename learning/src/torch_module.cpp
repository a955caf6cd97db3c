#include "torch_module.h"

#include <dlfcn.h>
#include <link.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace uavsim::learning {
namespace {

const char kThisLibrary = 0;  // an address inside the program or library this code is linked into

/// The folders the dynamic loader searches for a library that the object holding this code asks
/// for (its run path, LD_LIBRARY_PATH, the system's folders), in its order. The search is done
/// here rather than by dlopen of the bare name because a sanitizer's dlopen interceptor makes the
/// sanitizer's own library the caller, whose run path has no uavsim in it.
std::vector<std::string> LoaderSearchPath() {
  Dl_info info;
  link_map* self = nullptr;
  if (dladdr1(&kThisLibrary, &info, reinterpret_cast<void**>(&self), RTLD_DL_LINKMAP) == 0 ||
      self == nullptr)
    return {};
  Dl_serinfo size;
  if (dlinfo(self, RTLD_DI_SERINFOSIZE, &size) != 0) return {};
  std::vector<Dl_serinfo> buffer(size.dls_size / sizeof(Dl_serinfo) + 1);
  Dl_serinfo* search = buffer.data();
  dlinfo(self, RTLD_DI_SERINFOSIZE, search);  // the counts, which RTLD_DI_SERINFO expects
  if (dlinfo(self, RTLD_DI_SERINFO, search) != 0) return {};
  std::vector<std::string> folders;
  for (unsigned i = 0; i < search->dls_cnt; ++i) {
    // A relative entry (an empty one of a run path is the working folder) is left out: the
    // module is never taken from wherever the user stands.
    const std::string folder = search->dls_serpath[i].dls_name;
    if (folder.starts_with('/')) folders.push_back(folder);
  }
  return folders;
}

const TorchFunctions& Load() {
  const std::vector<std::string> folders = LoaderSearchPath();
  std::string file;
  for (const std::string& folder : folders) {
    if (access((folder + "/" + kTorchModuleFile).c_str(), R_OK) == 0) {
      file = folder + "/" + kTorchModuleFile;
      break;
    }
  }
  const std::string needs = std::string("training needs ") + kTorchModuleFile +
                            ", the libtorch half of uavsim's learning library";
  if (file.empty()) {
    std::string searched;
    for (const std::string& folder : folders) searched += (searched.empty() ? "" : ", ") + folder;
    throw TorchModuleError(needs +
                           ", and none is in the folders this program loads libraries from (" +
                           searched + ")");
  }
  // RTLD_LOCAL: libtorch's symbols serve the module alone.
  void* module = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (module == nullptr) throw TorchModuleError(needs + ", and it cannot be loaded: " + dlerror());
  const void* functions = dlsym(module, kTorchFunctionsSymbol);
  if (functions == nullptr)
    throw TorchModuleError(file + " is not uavsim's: it has no " + kTorchFunctionsSymbol);
  return *static_cast<const TorchFunctions*>(functions);
}

}  // namespace

const TorchFunctions& Torch() {
  static const TorchFunctions& functions = Load();  // a failed load throws and is tried again
  return functions;
}

}  // namespace uavsim::learning
