// BLEU, ROUGE-L and CIDEr-D of candidate captions, as caption_metrics.h defines them.
#include "trainer/evaluate/caption_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <unordered_map>
#include <unordered_set>

#include "core/error.h"

namespace mg {
namespace {

constexpr size_t kMaxOrder = 4;   // n-grams of 1..4 words, for BLEU-4 and CIDEr-D
constexpr double kRougeBeta = 1.2;
constexpr double kCiderSigma = 6.0;

// n-gram -> count. An n-gram is its words joined by ' ': words hold no space, so the
// key is unique across orders too (the document frequencies share one map).
using NgramCounts = std::unordered_map<std::string, int64_t>;

struct Sentence {
  std::vector<std::string> words;
  std::array<NgramCounts, kMaxOrder> ngrams;  // [n - 1]: the n-grams
};

Sentence make_sentence(const std::string& text) {
  Sentence s;
  s.words = caption_tokens(text);
  for (size_t i = 0; i < s.words.size(); ++i) {
    std::string gram;
    for (size_t n = 0; n < kMaxOrder && i + n < s.words.size(); ++n) {
      if (n > 0) gram += ' ';
      gram += s.words[i + n];
      ++s.ngrams[n][gram];
    }
  }
  return s;
}

struct Item {
  Sentence candidate;
  std::vector<Sentence> refs;
};

// BLEU's corpus sums: clipped matches and candidate n-grams per order, and lengths.
struct BleuTotals {
  std::array<int64_t, kMaxOrder> matched{}, total{};
  int64_t candidate_words = 0, reference_words = 0;
};

void add_bleu_counts(const Item& item, BleuTotals& t) {
  for (size_t n = 0; n < kMaxOrder; ++n) {
    int64_t matched = 0, total = 0;
    for (const auto& [gram, count] : item.candidate.ngrams[n]) {
      int64_t most = 0;  // the largest count in any one reference
      for (const Sentence& ref : item.refs) {
        auto it = ref.ngrams[n].find(gram);
        if (it != ref.ngrams[n].end()) most = std::max(most, it->second);
      }
      matched += std::min(count, most);
      total += count;
    }
    t.matched[n] += matched;
    t.total[n] += std::max<int64_t>(1, total);  // nltk counts a too-short candidate as 1
  }
  const int64_t c = int64_t(item.candidate.words.size());
  int64_t closest = int64_t(item.refs[0].words.size());
  for (const Sentence& ref : item.refs) {
    const int64_t r = int64_t(ref.words.size());
    if (std::abs(r - c) < std::abs(closest - c) || (std::abs(r - c) == std::abs(closest - c) && r < closest))
      closest = r;
  }
  t.candidate_words += c;
  t.reference_words += closest;
}

void finish_bleu(const BleuTotals& t, CaptionScores& s) {
  // Also covers a corpus of empty candidates, whose brevity penalty would divide by 0.
  if (t.matched[0] == 0) return;
  const double bp = t.candidate_words > t.reference_words
                        ? 1.0
                        : std::exp(1.0 - double(t.reference_words) / double(t.candidate_words));
  s.bleu1 = bp * double(t.matched[0]) / double(t.total[0]);
  double log_sum = 0;
  for (size_t n = 0; n < kMaxOrder; ++n) {
    if (t.matched[n] == 0) return;
    log_sum += std::log(double(t.matched[n]) / double(t.total[n]));
  }
  s.bleu4 = bp * std::exp(log_sum / double(kMaxOrder));
}

int64_t lcs_length(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<int64_t> row(b.size() + 1, 0);  // row[j]: LCS of the a-prefix and b[0, j)
  for (const std::string& x : a) {
    int64_t diagonal = 0;
    for (size_t j = 1; j <= b.size(); ++j) {
      const int64_t above = row[j];
      row[j] = x == b[j - 1] ? diagonal + 1 : std::max(row[j], row[j - 1]);
      diagonal = above;
    }
  }
  return row[b.size()];
}

double rouge_l(const Item& item) {
  const auto& cand = item.candidate.words;
  if (cand.empty()) return 0;
  double p = 0, r = 0;  // best precision and best recall, possibly from different references
  for (const Sentence& ref : item.refs) {
    const double lcs = double(lcs_length(ref.words, cand));
    p = std::max(p, lcs / double(cand.size()));
    r = std::max(r, lcs / double(ref.words.size()));
  }
  if (p == 0 || r == 0) return 0;
  const double b2 = kRougeBeta * kRougeBeta;
  return (1 + b2) * p * r / (r + b2 * p);
}

// A sentence's tf-idf weights per order, their norms, and its length as CIDEr-D measures it.
struct CiderVector {
  std::array<std::unordered_map<std::string, double>, kMaxOrder> weight;
  std::array<double, kMaxOrder> norm{};
  int64_t length = 0;  // words
};

CiderVector cider_vector(const Sentence& s, const NgramCounts& df, double log_items) {
  CiderVector v;
  for (size_t n = 0; n < kMaxOrder; ++n) {
    for (const auto& [gram, tf] : s.ngrams[n]) {
      auto it = df.find(gram);
      const double freq = it == df.end() ? 1.0 : double(it->second);  // unseen: as if in 1 item
      const double w = double(tf) * (log_items - std::log(freq));
      v.weight[n][gram] = w;
      v.norm[n] += w * w;
    }
    v.norm[n] = std::sqrt(v.norm[n]);
  }
  v.length = int64_t(s.words.size());
  return v;
}

// The sum over orders of the clipped, length-penalised cosine of candidate and reference.
double cider_similarity(const CiderVector& cand, const CiderVector& ref) {
  const double d = double(cand.length - ref.length);
  const double penalty = std::exp(-(d * d) / (2 * kCiderSigma * kCiderSigma));
  double sum = 0;
  for (size_t n = 0; n < kMaxOrder; ++n) {
    double val = 0;
    for (const auto& [gram, w] : cand.weight[n]) {
      auto it = ref.weight[n].find(gram);
      if (it != ref.weight[n].end()) val += std::min(w, it->second) * it->second;
    }
    // Weights are >= 0 (df <= items), so a zero norm means a zero sum: it stays 0.
    if (cand.norm[n] != 0 && ref.norm[n] != 0) val /= cand.norm[n] * ref.norm[n];
    sum += val * penalty;
  }
  return sum;
}

double cider_d(const std::vector<Item>& items) {
  NgramCounts df;  // items with the n-gram in any of their references
  for (const Item& item : items) {
    std::unordered_set<std::string> seen;
    for (const Sentence& ref : item.refs)
      for (const NgramCounts& order : ref.ngrams)
        for (const auto& entry : order) seen.insert(entry.first);
    for (const std::string& gram : seen) ++df[gram];
  }
  const double log_items = std::log(double(items.size()));
  double total = 0;
  for (const Item& item : items) {
    const CiderVector cand = cider_vector(item.candidate, df, log_items);
    double sum = 0;
    for (const Sentence& ref : item.refs) sum += cider_similarity(cand, cider_vector(ref, df, log_items));
    total += 10.0 * sum / double(kMaxOrder * item.refs.size());
  }
  return total / double(items.size());
}

}  // namespace

std::vector<std::string> caption_tokens(const std::string& text) {
  std::vector<std::string> words;
  std::string run;
  auto end_run = [&] {
    const size_t first = run.find_first_not_of('\'');
    if (first != std::string::npos) words.push_back(run.substr(first, run.find_last_not_of('\'') - first + 1));
    run.clear();
  };
  for (const char ch : text) {
    if (ch >= 'A' && ch <= 'Z') run += char(ch - 'A' + 'a');
    else if ((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '\'') run += ch;
    else end_run();
  }
  end_run();
  return words;
}

CaptionScores score_captions(const std::vector<std::string>& candidates,
                             const std::vector<std::vector<std::string>>& references) {
  if (candidates.size() != references.size())
    throw bad_input("caption metrics: " + std::to_string(candidates.size()) + " candidate captions but " +
                    std::to_string(references.size()) + " reference lists; each candidate needs its item's references");
  if (candidates.empty()) throw bad_input("caption metrics: no captions to score");
  std::vector<Item> items(candidates.size());
  for (size_t i = 0; i < items.size(); ++i) {
    if (references[i].empty()) throw bad_input("caption metrics: the item has no reference caption").row(int64_t(i));
    items[i].candidate = make_sentence(candidates[i]);
    for (size_t j = 0; j < references[i].size(); ++j) {
      items[i].refs.push_back(make_sentence(references[i][j]));
      if (items[i].refs.back().words.empty())
        throw bad_input("caption metrics: reference caption " + std::to_string(j) + " of the item has no words")
            .row(int64_t(i));
    }
  }
  CaptionScores s;
  s.count = int64_t(items.size());
  BleuTotals bleu;
  double rouge_sum = 0;
  for (const Item& item : items) {
    add_bleu_counts(item, bleu);
    rouge_sum += rouge_l(item);
  }
  finish_bleu(bleu, s);
  s.rouge_l = rouge_sum / double(items.size());
  s.cider = cider_d(items);
  return s;
}

}  // namespace mg
