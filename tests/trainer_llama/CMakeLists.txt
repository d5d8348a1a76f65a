mg_test(test_trainer_llama LABELS unit DEPS mg_trainer_llama)
mg_use_torch(test_trainer_llama)
# Compile as PIC like the shared torch PCH (an executable defaults to -fPIE, which
# would make gcc reject the PCH and re-parse <torch/torch.h> in every TU).
