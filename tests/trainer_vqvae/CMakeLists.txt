# VQ-VAE: unit tests (model, quantizer, weights, training + resume, the convolution path's
# kernel choice, tokenize, the python3-torch oracle) and CLI integration tests
# (vqvae-train / tokenize / decode runs).
# The torch test sources build as an OBJECT library (position-independent like the
# shared precompiled <torch/torch.h>, which an executable's -fPIE would not reuse).
set(dir ${CMAKE_CURRENT_SOURCE_DIR})
add_library(trainer_vqvae_test_objs OBJECT ${dir}/test_vqvae_model.cpp ${dir}/test_vqvae_io.cpp
            ${dir}/winograd_conv1d_test.cpp ${dir}/test_vqvae_conv_choice.cpp
            ${dir}/vqvae_test_util.cpp)
target_link_libraries(trainer_vqvae_test_objs PUBLIC mg_trainer_vqvae mg_test_common GTest::gtest
                      PRIVATE mg_warnings)
mg_use_torch(trainer_vqvae_test_objs)
mg_test(test_trainer_vqvae LABELS unit DEPS mg_trainer_vqvae
        SOURCES $<TARGET_OBJECTS:trainer_vqvae_test_objs>)

mg_test(test_trainer_vqvae_cli LABELS integration
        DEPS mg_dataprep_h5 mg_dataprep_motion mg_dataprep_npy mg_checkpoints_safetensors
        SOURCES ${dir}/test_vqvae_cli.cpp)
