# Instruction datasets: codes.h5 + captions -> tokenized Alpaca-style examples for the
# four MotionGPT tasks (+ in-betweening), written as instructions.h5.
mg_component(dataprep_instruct DEPS mg_core mg_dataprep_h5 mg_dataprep_tokenizer)
