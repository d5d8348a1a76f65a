mg_test(test_trainer_evaluate LABELS unit DEPS mg_trainer_evaluate)
