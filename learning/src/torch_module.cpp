// The functions of classifier.h that run libtorch: each checks its input here, then calls the
// libtorch module, loaded by the first of them (torch_module.h).
#include "torch_module.h"

#include <dlfcn.h>
#include <link.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace uavsim::learning {
namespace {

namespace fs = std::filesystem;

const char kThisLibrary = 0;  // an address inside the program or library this code is linked into

/// The folders the dynamic loader searches for a library that the object holding this code asks
/// for, in its order: LD_LIBRARY_PATH, the object's run path, the system's folders. The search is
/// done here rather than by dlopen of the bare name because a sanitizer's dlopen interceptor makes
/// the sanitizer's own library the caller, whose run path has no uavsim in it.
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

/// Loads the first module file of the search path. Throws TorchModuleError, naming the folders
/// searched, the loader's reason or the module's other build.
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
  const auto* functions = static_cast<const TorchFunctions*>(dlsym(module, kTorchFunctionsSymbol));
  if (functions == nullptr || std::string(functions->version) != UAVSIM_VERSION ||
      functions->layout != kTorchModuleLayout) {
    const std::string which =
        functions == nullptr
            ? std::string("not uavsim's")
            : std::string("of uavsim ") + functions->version + " built from other sources";
    dlclose(module);
    throw TorchModuleError(needs + " " UAVSIM_VERSION ", and " + file + " is " + which);
  }
  return *functions;
}

const TorchFunctions& Torch() {
  static const TorchFunctions& functions = Load();  // a failed load throws and is tried again
  return functions;
}

void CheckSet(const ImageSet& set, int size, const char* what) {
  if (set.size != size) {
    throw std::invalid_argument(std::string(what) + " images are " + std::to_string(set.size) +
                                " px; the model reads " + std::to_string(size) + " px");
  }
  if (set.pixels.size() != static_cast<size_t>(set.count()) * 3 * size * size) {
    throw std::invalid_argument(std::string(what) + " set: pixel buffer does not match its labels");
  }
}

}  // namespace

ImageSet ReadImageFolder(const fs::path& root, int size) {
  if (size < 8)
    throw std::invalid_argument("input size " + std::to_string(size) + ": expected at least 8 px");
  if (!fs::is_directory(root)) throw std::runtime_error(root.string() + ": no such folder");
  for (const fs::directory_entry& entry : fs::directory_iterator(root)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() &&
        std::find(kClassNames.begin(), kClassNames.end(), name) == kClassNames.end()) {
      throw std::runtime_error(entry.path().string() +
                               ": unknown class folder; allowed: default, fire, smoke");
    }
  }
  return Torch().read_image_folder(root, size);
}

TrainResult TrainClassifier(const ImageSet& train, const ImageSet& test,
                            const TrainingOptions& options, const BatchProgress& progress) {
  if (train.count() == 0) throw std::invalid_argument("no training images");
  if (options.epochs < 1 || options.batch < 1 || !(options.lr > 0.0) || options.threads < 1) {
    throw std::invalid_argument("training options: epochs, batch, lr and threads must be > 0");
  }
  CheckSet(train, options.input_size, "training");
  if (test.count() > 0) CheckSet(test, options.input_size, "test");
  return Torch().train_classifier(train, test, options, progress);
}

double BareTrainingSamplesPerSecond(const TrainingOptions& options, std::int64_t samples) {
  return Torch().bare_training_samples_per_second(options, samples);
}

}  // namespace uavsim::learning
