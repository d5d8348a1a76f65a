# SentencePiece tokenizer wrapper (load, encode/decode, special ids) and BPE training.
mg_component(dataprep_tokenizer DEPS mg_dataprep_core mg_sentencepiece)
