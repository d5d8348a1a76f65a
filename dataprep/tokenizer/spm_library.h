#pragma once
// The SentencePiece shim (shim/sentencepiece_shim.h), loaded once per process with
// dlopen(RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND). Lookup order: $MOTIONGPT_SPM_SHIM, the
// places core/install_layout.h names beside the running executable (build tree or
// install), then the build tree's path compiled in (for test executables elsewhere).
#include "dataprep/tokenizer/shim/sentencepiece_shim.h"

namespace mg {

struct SpmApi {
  decltype(&mg_spm_load) load;
  decltype(&mg_spm_free) free;
  decltype(&mg_spm_vocab_size) vocab_size;
  decltype(&mg_spm_special_id) special_id;
  decltype(&mg_spm_encode) encode;
  decltype(&mg_spm_decode) decode;
  decltype(&mg_spm_piece) piece;
  decltype(&mg_spm_train) train;
  decltype(&mg_spm_free_buffer) free_buffer;
};

// Throws mg::Error (Internal) naming the paths tried when the shim cannot be loaded.
const SpmApi& spm_api();

}  // namespace mg
