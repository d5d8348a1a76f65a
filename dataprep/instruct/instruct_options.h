#pragma once
// `instruct:` — codes.h5 + captions -> tokenized instruction data (instructions.h5).
// Defaults reproduce the reference (docs/method.md#instruction-data) except where the
// reference has a defect (docs/method.md#reference-defects-not-copied): caption time spans
// are honoured (spans: honour).
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

struct InstructOptions {
  // Inputs and output, relative to run.work_dir.
  std::string codes = "codes.h5";              // written by `tokenize`
  std::string motions;                         // captions; empty = data.output
  std::string tokenizer = "tokenizer.model";   // the base model's SentencePiece model
  std::string output = "instructions.h5";      // stats go to <stem>.stats.json beside it

  // The demo has no LLaMA tokenizer to ship: when set, a small BPE model is trained on
  // the train captions and code strings and written to `tokenizer` before building.
  bool train_tokenizer = false;
  int tokenizer_vocab_size = 512;
  // The trained tokenizer spells every code as one piece ("17", "230") instead of one
  // digit each (LLaMA's way, the default): shorter answers, and copying a condition is
  // copying a token. The code grammar handles both.
  bool tokenizer_code_pieces = false;

  // Tasks in the file: t2m, init, last, key (the paper's four, the default) and ours, off
  // unless listed: inbetween (initial + last codes), predict (the first codes),
  // predict_notext and inbetween_notext (the same without the caption) and m2t (the
  // motion's codes in, its caption out). docs/method.md#tasks-and-conditions.
  std::vector<std::string> tasks = {"t2m", "init", "last", "key"};
  // Tasks whose answers list the codes from the last to the first (ours, none in the
  // reference; docs/method.md#answer-layouts): the model then starts a `last` answer with
  // its condition, as it starts an `init` one. generate and evaluate turn such answers
  // back into time order, so the same setting must reach every stage (it is one config).
  std::vector<std::string> reversed_tasks;
  // How a key answer lists its codes (docs/method.md#answer-layouts): in_place (the
  // reference: the motion in time order, the keys where they fall) | keys_first (ours:
  // the key codes first, then the runs of codes around them, separated by ';') |
  // keys_then_motion (ours: the key codes first, then the motion with a ';' before each key).
  std::string key_answer = "in_place";
  // Groups written. test is for evaluation prompts only (the reference never trains on
  // it); codes.h5 must hold every listed split, and none may come out empty.
  std::vector<std::string> splits = {"train", "val"};

  std::string captions = "one";   // one (reference: one random caption per motion,
                                  // shared by its tasks) | one_per_task | all
  std::string spans = "honour";   // honour: a caption of a sub-span gets that span's
                                  // codes | ignore: the reference's whole-clip pairing
  int min_span_codes = 10;        // a span caption with fewer codes is not used
                                  // (10 codes = HumanML3D's 40-frame minimum)

  int init_codes = 1;             // N first codes for init (and inbetween)
  int last_codes = 1;             // N last codes for last (and inbetween)
  int key_min = 3;                // key: K uniform in [key_min, key_max] codes,
  int key_max = 5;                //      without replacement, in temporal order
  double predict_min = 0.2;       // predict, predict_notext: the first round(f L) codes
  double predict_max = 0.4;       //   (at least 1, at most L - 1), f uniform in [min, max]

  int max_seq_len = 512;          // longer examples are dropped and counted, never cut
  int64_t seed = -1;              // -1 = run.seed
};

}  // namespace mg
