#pragma once
// MANIFEST.json of a checkpoint directory:
//   {"format": "motiongpt-checkpoint", "version": 1, "step": 100,
//    "files": {"adapter.safetensors": {"bytes": 1234, "sha256": "<64 hex>"}, ...}}
// Paths are relative to the directory ('/'-separated for files in subfolders).
#include <cstdint>
#include <string>

namespace mg {

// fsyncs every file and subfolder under `dir`, then writes and fsyncs MANIFEST.json
// listing them, and fsyncs `dir`. Throws mg::Error (Internal) for a file that is not a
// regular file or for a MANIFEST.json the caller created itself.
void write_checkpoint_manifest(const std::string& dir, int64_t step);

}  // namespace mg
