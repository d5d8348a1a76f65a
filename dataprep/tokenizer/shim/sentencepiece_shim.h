#pragma once
// A C interface over SentencePiece, built as its own shared library and loaded with
// dlopen(RTLD_LOCAL | RTLD_DEEPBIND). Why: Debian's libsentencepiece bundles and
// exports protobuf-lite 3.14, while libtorch uses the system protobuf 3.21; linked into
// one process the two copies' symbols collide and the program crashes at start-up.
// Loaded locally with deep binding, SentencePiece only ever sees its own protobuf.
#include <stddef.h>

extern "C" {

typedef struct mg_spm mg_spm;

// nullptr on failure, with the reason in err (NUL-terminated, at most errlen bytes).
mg_spm* mg_spm_load(const char* bytes, size_t len, char* err, size_t errlen);
void mg_spm_free(mg_spm* sp);
int mg_spm_vocab_size(const mg_spm* sp);
int mg_spm_special_id(const mg_spm* sp, int which);  // 0 bos, 1 eos, 2 pad, 3 unk
// The result is copied into out (capacity cap); the return value is the full size
// (call again with a larger buffer when it exceeds cap), or -1 on failure.
long mg_spm_encode(const mg_spm* sp, const char* text, size_t len, int* out, long cap);
long mg_spm_decode(const mg_spm* sp, const int* ids, long n, char* out, long cap);
long mg_spm_piece(const mg_spm* sp, int id, char* out, long cap);
// Trains from `n` sentences with trainer flags "key=value" (n_args of them). On
// success returns the serialized model in *model (free with mg_spm_free_buffer).
int mg_spm_train(const char* const* args, long n_args, const char* const* sentences,
                 long n, char** model, size_t* model_len, char* err, size_t errlen);
void mg_spm_free_buffer(char* p);
}
