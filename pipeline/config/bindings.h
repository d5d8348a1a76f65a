#pragma once
// One bind() per section; each lives in bind_<section>.cpp beside this file.
#include "pipeline/config/binder.h"
#include "pipeline/config/config.h"

namespace mg::config {

void bind(Binder& b, RunOptions& o);
void bind(Binder& b, PrepareOptions& o);
void bind(Binder& b, VqvaeOptions& o);
void bind(Binder& b, TokenizeOptions& o);
void bind(Binder& b, InstructOptions& o);
void bind(Binder& b, ModelOptions& o);
void bind(Binder& b, BaseLmOptions& o);
void bind(Binder& b, LoraOptions& o);
void bind(Binder& b, FinetuneOptions& o);
void bind(Binder& b, GenerateOptions& o);
void bind(Binder& b, EvaluateOptions& o);
void bind(Binder& b, EvaluatorTrainOptions& o);

// Binds every section of the root config.
void bind(Binder& b, Config& c);

}  // namespace mg::config
