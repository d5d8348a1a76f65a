#pragma once
// Edits of a serialized SentencePiece ModelProto without protobuf (its bundled copy
// clashes with libtorch's; see shim/sentencepiece_shim.h). The wire format is small:
// ModelProto field 1 repeats SentencePiece {1: piece text, 2: score, 3: type}, field 2
// is the TrainerSpec; every other field is copied byte for byte.
#include <string>

namespace mg {

// `proto` with every occurrence of `from` replaced by `to` in each piece's text and in
// the trainer spec's string fields (its record of the user-defined symbols).
// mg::Error (Internal) when `proto` is not a well-formed ModelProto.
std::string replace_in_model_proto(const std::string& proto, const std::string& from, const std::string& to);

}  // namespace mg
