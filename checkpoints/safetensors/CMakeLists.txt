# safetensors read (mmap, validated header) / write, and Hugging Face weight folders.
mg_component(checkpoints_safetensors DEPS mg_core)

# libFuzzer target for the header parser (clang only). It compiles the parser and the
# JSON/error code it relies on into itself, so all of it carries coverage
# instrumentation without touching how the other components are built.
if(MOTIONGPT_FUZZ)
  add_subdirectory(fuzz)
endif()
