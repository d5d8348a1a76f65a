# Unit tests of the fine-tuning blocks, and end-to-end runs of `motiongpt finetune`
# directly and under `mpirun -np 2` (label mpi; each spawns its own mpirun, as root
# with --allow-run-as-root). The tiny model/data builder is one library shared by both.
add_library(mg_test_tiny_finetune STATIC ${CMAKE_CURRENT_SOURCE_DIR}/tiny_run.cpp)
target_link_libraries(mg_test_tiny_finetune PUBLIC mg_trainer_llama mg_dataprep_h5 mg_test_common PRIVATE mg_warnings)
mg_use_torch(mg_test_tiny_finetune)

mg_test(test_trainer_finetune LABELS unit DEPS mg_trainer_finetune mg_test_tiny_finetune
        SOURCES
                ${CMAKE_CURRENT_SOURCE_DIR}/test_micro_batch.cpp)
mg_use_torch(test_trainer_finetune)

mg_test(test_trainer_finetune_runs LABELS mpi TIMEOUT 300 DEPS mg_test_tiny_finetune mg_checkpoints_store
        SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_finetune_runs.cpp ${CMAKE_CURRENT_SOURCE_DIR}/test_finetune_disk_full.cpp)
add_dependencies(test_trainer_finetune_runs motiongpt)
