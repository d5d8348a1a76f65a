# The demo base's pretraining: full-parameter gradients of the LLaMA against the float64
# PyTorch oracle, the corpus rules (never the task), and a loss that falls.
mg_test(test_trainer_base_lm LABELS unit DEPS mg_trainer_base_lm mg_dataprep_synthetic mg_dataprep_prepare
        SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_pretrain.cpp ${CMAKE_CURRENT_SOURCE_DIR}/tiny_corpus.cpp)
mg_use_torch(test_trainer_base_lm)
target_compile_definitions(test_trainer_base_lm PRIVATE MG_LLAMA_ORACLE="${CMAKE_SOURCE_DIR}/tests/trainer_llama/hf_llama_oracle.py")

# The same pretraining shared among the ranks of `mpirun -np 2` and `-np 3` (label mpi).
mg_mpi_test(test_trainer_base_lm_mpi PREFIX trainer_base_lm.mpi_pretrain
            SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpi_pretrain.cpp ${CMAKE_CURRENT_SOURCE_DIR}/tiny_corpus.cpp
            DEPS mg_trainer_base_lm mg_test_common)
mg_use_torch(test_trainer_base_lm_mpi)
