# pipeline: the `motiongpt` CLI, the typed config and the stage runner.
file(GLOB config_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/config/*.cpp)
file(GLOB stage_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stages/*.cpp)

# configs/demo.yaml is compiled in: `motiongpt pipeline run` without a file uses it.
set(demo_yaml ${CMAKE_SOURCE_DIR}/configs/demo.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${demo_yaml})
file(READ ${demo_yaml} MG_DEMO_YAML)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_demo.cpp CONTENT
"// Generated from configs/demo.yaml by pipeline/CMakeLists.txt.
#include \"pipeline/config/config.h\"
namespace mg {
const std::string& embedded_demo_config() {
  static const std::string text = R\"MGDEMO(@MG_DEMO_YAML@)MGDEMO\";
  return text;
}
}  // namespace mg
" @ONLY)

add_library(mg_pipeline STATIC ${config_srcs} ${stage_srcs} ${CMAKE_CURRENT_BINARY_DIR}/embedded_demo.cpp)
target_include_directories(mg_pipeline PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(mg_pipeline PUBLIC yaml-cpp spdlog::spdlog mg_core mg_dataprep_prepare mg_trainer_vqvae mg_dataprep_instruct mg_trainer_finetune mg_trainer_llama
                      mg_trainer_base_lm mg_trainer_generate mg_trainer_evaluator mg_trainer_evaluate mg_launch_defaults
                      PRIVATE mg_warnings)

# `motiongpt` is a small launcher (cli/launcher.cpp) that sets the OpenMP environment and
# then dlopens the program proper, libmotiongpt_cli.so, from its own folder.
add_library(motiongpt_cli SHARED ${CMAKE_CURRENT_SOURCE_DIR}/cli/entry.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli.cpp
            ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_args.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/blas_check.cpp)
# Every symbol resolved at link time: a missing source is a build error, not a failure
# of the launcher's dlopen at run time.
target_link_options(motiongpt_cli PRIVATE -Wl,--no-undefined)
target_link_libraries(motiongpt_cli PRIVATE mg_pipeline mg_trainer_runtime mg_warnings ${CMAKE_DL_LIBS})
set_target_properties(motiongpt_cli PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(motiongpt ${CMAKE_CURRENT_SOURCE_DIR}/cli/launcher.cpp)
target_link_libraries(motiongpt PRIVATE mg_launch_defaults mg_warnings ${CMAKE_DL_LIBS})
set_target_properties(motiongpt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(motiongpt motiongpt_cli)

# `cmake --install build --prefix P`: P/bin/motiongpt, its libraries in P/lib/motiongpt/
# where the launcher and the tokenizer look for them (core/install_layout.h), and the
# presets in P/share/motiongpt/configs/. Nothing in the tree depends on P: it can be
# moved. Libraries outside the build tree (an official libtorch in /opt, say) stay
# reachable through their absolute RPATH.
set_target_properties(motiongpt_cli mg_sentencepiece_shim PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
install(TARGETS motiongpt RUNTIME DESTINATION bin)
install(TARGETS motiongpt_cli mg_sentencepiece_shim LIBRARY DESTINATION lib/motiongpt)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/configs/ DESTINATION share/motiongpt/configs
        FILES_MATCHING PATTERN "*.yaml")
