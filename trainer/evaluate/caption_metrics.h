#pragma once
// Caption quality of motion-to-text answers: corpus BLEU-1 and BLEU-4, ROUGE-L and
// CIDEr-D of candidate captions against each item's reference captions. The definitions
// are those of the tools caption papers report with, so our numbers compare with theirs:
//   BLEU    nltk 3.8 `corpus_bleu`, default settings (no smoothing). Per order n, the
//           candidate's n-gram counts clipped by the largest count in any one reference,
//           summed over the corpus, over the sum of max(1, candidate n-grams) (so a
//           candidate too short for order n still adds 1 below). Brevity penalty over the
//           corpus: c = candidate words, r = sum of the reference lengths closest to each
//           candidate (ties to the shorter); 1 if c > r, 0 if c = 0, else exp(1 - r/c).
//           BLEU-1 = BP p1, BLEU-4 = BP (p1 p2 p3 p4)^(1/4). No unigram match at all: both
//           0. Some order without a match: BLEU-4 is 0 (nltk warns and returns a value
//           below 1e-76, having replaced the zero by the smallest double).
//   ROUGE-L pycocoevalcap's Rouge: per candidate, P = LCS/|candidate| and R = LCS/|ref|
//           for each reference, the best P and the best R (each over all references),
//           score = (1 + b^2) P R / (R + b^2 P) with b = 1.2, 0 when P or R is 0; the
//           mean over candidates.
//   CIDEr-D pycocoevalcap's Cider (which is CIDEr-D), n = 1..4, sigma = 6. Document
//           frequency df(g) = the number of items with g in any of their references;
//           weight of g in a sentence = tf(g) (log N - log max(1, df(g))), N = items. Per
//           order, sum over the candidate's g of min(w_cand, w_ref) w_ref over the two
//           vectors' norms (0 when a norm is 0), times exp(-d^2 / (2 sigma^2)) where d is
//           the difference in words (pycocoevalcap counts bigrams, words - 1: the same d,
//           as references have words and an empty candidate scores 0 either way). Mean
//           over orders, mean over references, times 10; mean over items.
// All of it on caption_tokens(). Plain C++; single-threaded; deterministic.
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

struct CaptionScores {
  double bleu1 = 0, bleu4 = 0;  // in [0, 1]
  double rouge_l = 0;           // in [0, 1]
  double cider = 0;             // CIDEr-D, in [0, 10]
  int64_t count = 0;            // candidates scored
};

// The words every metric compares: the runs of ASCII letters, digits and apostrophes,
// lower-cased, with apostrophes at either end of a run removed ("'Walks'" -> "walks",
// "person's" stays one word), empty runs dropped. Everything else separates words,
// non-ASCII bytes included. In Python (tests/trainer_evaluate/caption_metrics_oracle.py):
//   [t.lower().strip("'") for t in re.findall(r"[A-Za-z0-9']+", text)], empty ones dropped.
std::vector<std::string> caption_tokens(const std::string& text);

// Scores candidates[i] against references[i] (one or more captions each). A candidate
// without words is valid: its ROUGE-L and CIDEr-D are 0, and in BLEU it matches nothing
// but, as in nltk, adds 1 to each order's count and its shortest reference's length to
// r. Throws mg::Error (BadInput) when the corpus is empty, the two lists differ in
// length, or an item has no reference or a reference without words (the row names the
// item).
CaptionScores score_captions(const std::vector<std::string>& candidates,
                             const std::vector<std::vector<std::string>>& references);

}  // namespace mg
