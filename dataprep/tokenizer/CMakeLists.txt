# SentencePiece tokenizer wrapper (load, encode/decode, special ids) and BPE training.
# SentencePiece itself lives in a separate shared library loaded with RTLD_DEEPBIND
# (see shim/sentencepiece_shim.h: its bundled protobuf collides with libtorch's).
add_library(mg_sentencepiece_shim SHARED ${CMAKE_CURRENT_SOURCE_DIR}/shim/sentencepiece_shim.cpp)
target_include_directories(mg_sentencepiece_shim PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(mg_sentencepiece_shim PRIVATE mg_sentencepiece)
set_target_properties(mg_sentencepiece_shim PROPERTIES CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

mg_component(dataprep_tokenizer DEPS mg_core ${CMAKE_DL_LIBS})
add_dependencies(mg_dataprep_tokenizer mg_sentencepiece_shim)
target_compile_definitions(mg_dataprep_tokenizer PRIVATE
    MG_SPM_SHIM_PATH="$<TARGET_FILE:mg_sentencepiece_shim>")
