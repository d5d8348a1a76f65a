# evaluator-train through the built CLI: a small run on the synthetic dataset reaches a
# retrieval score well above chance and writes the five files evaluate reads; SIGTERM and
# resume end bit-identical to an uninterrupted run; 2 ranks equal 1 rank; evaluator-import
# installs the same folder and refuses mismatched files.
mg_test(test_trainer_evaluator LABELS mpi TIMEOUT 900 DEPS mg_test_tiny_finetune mg_trainer_evaluator)
add_dependencies(test_trainer_evaluator motiongpt)
mg_use_torch(test_trainer_evaluator)
