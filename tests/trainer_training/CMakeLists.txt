# The shared training blocks: AdamW against libtorch's own torch::optim::AdamW, the
# schedules against values worked by hand, trainer state, resume policy, metrics.csv.
mg_test(test_trainer_training LABELS unit DEPS mg_trainer_training)
mg_use_torch(test_trainer_training)
