#include "dataprep/tokenizer/spm_library.h"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/install_layout.h"

namespace mg {
namespace {

constexpr const char* kShimName = "libmg_sentencepiece_shim.so";

std::vector<std::string> candidates() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("MOTIONGPT_SPM_SHIM"); env && *env) paths.push_back(env);
  char exe[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    const std::string self(exe, size_t(n));
    for (const auto& p : runtime_library_candidates(self.substr(0, self.rfind('/')), kShimName)) paths.push_back(p);
  }
  paths.push_back(MG_SPM_SHIM_PATH);
  return paths;
}

template <class F>
void bind(void* lib, const char* name, F& fn, const std::string& path) {
  fn = reinterpret_cast<F>(::dlsym(lib, name));
  if (!fn) throw internal_error(std::string("SentencePiece shim lacks ") + name).file(path);
}

SpmApi load_api() {
  std::string tried;
  for (const auto& path : candidates()) {
    void* lib = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND);
    if (!lib) {
      tried += "\n  " + path + ": " + ::dlerror();
      continue;
    }
    SpmApi api;
    bind(lib, "mg_spm_load", api.load, path);
    bind(lib, "mg_spm_free", api.free, path);
    bind(lib, "mg_spm_vocab_size", api.vocab_size, path);
    bind(lib, "mg_spm_special_id", api.special_id, path);
    bind(lib, "mg_spm_encode", api.encode, path);
    bind(lib, "mg_spm_decode", api.decode, path);
    bind(lib, "mg_spm_piece", api.piece, path);
    bind(lib, "mg_spm_train", api.train, path);
    bind(lib, "mg_spm_free_buffer", api.free_buffer, path);
    return api;  // the library stays loaded for the life of the process
  }
  throw internal_error("cannot load the SentencePiece shim; tried:" + tried)
      .hint("set MOTIONGPT_SPM_SHIM to libmg_sentencepiece_shim.so");
}

}  // namespace

const SpmApi& spm_api() {
  static const SpmApi api = load_api();
  return api;
}

}  // namespace mg
