# generate: grammar, sampler, answer parser, KV-cache vs no-cache generation, the >= 1000
# sequence constrained-decoding claim, end-to-end sample files (numpy/PIL oracles) and
# bad input. Tiny random models are built in the tests (LLaMA vocabulary from the
# tokenizer fixture, or a BPE trained there; a random VQ-VAE).
mg_test(test_trainer_generate LABELS unit TIMEOUT 300
        DEPS mg_trainer_generate mg_trainer_llama mg_trainer_vqvae mg_dataprep_tokenizer
             mg_dataprep_bvh mg_dataprep_npy)
mg_use_torch(test_trainer_generate)
# Compile as PIC like the shared torch PCH (an executable defaults to -fPIE, which
# would make gcc reject the PCH and re-parse <torch/torch.h> in every TU).
