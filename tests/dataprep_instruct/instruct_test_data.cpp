#include "tests/dataprep_instruct/instruct_test_data.h"

#include <algorithm>
#include <cmath>
#include <regex>

#include "core/sha256.h"
#include "tests/common/test_env.h"

namespace mg::test {
namespace {

struct Lcg {
  uint32_t s;
  uint32_t next() { return s = s * 1664525u + 1013904223u; }
  int below(int n) { return int((next() >> 8) % uint32_t(n)); }
};

const char* const kCaptions[] = {
    "a person walks forward.", "someone jumps twice and lands softly.",
    "the man turns around slowly", "a figure kicks with the left leg.",
    "a person waves both hands above the head.", "walking in a circle, then stopping",
};

void add_caption(MotionsFile& m, int clip, const std::string& text, double start, double end) {
  m.caption_text.push_back(text);
  m.caption_tokens.push_back("");
  m.caption_motion.push_back(clip);
  m.caption_start.push_back(start);
  m.caption_end.push_back(end);
}

}  // namespace

InstructData make_instruct_data(int clips, uint32_t seed) {
  InstructData d;
  MotionsFile& m = d.motions;
  CodesFile& c = d.codes;
  m.dataset = "synthetic";
  m.offsets = {0};
  c.offsets = {0};
  Lcg rng{seed};
  const int dim = m.feature_dim;
  for (int i = 0; i < clips; ++i) {
    const int length = 10 + rng.below(40), crop = rng.below(4);
    const int rows = 4 * length + crop + rng.below(4);
    m.ids.push_back("clip" + std::to_string(i));
    m.offsets.push_back(m.offsets.back() + rows);
    c.ids.push_back(m.ids.back());
    c.motion.push_back(i);
    c.start.push_back(crop);
    for (int k = 0; k < length; ++k) c.codes.push_back(int16_t(rng.below(512)));
    c.offsets.push_back(int64_t(c.codes.size()));
    const int captions = 1 + rng.below(3);
    for (int k = 0; k < captions; ++k) {
      std::string text = kCaptions[rng.below(6)];
      if (rng.below(3) == 0) {
        // A span inside the clip, in whole tenths of a second.
        const double t0 = rng.below(rows / 4) / 10.0, t1 = t0 + (20 + rng.below(rows / 2)) / 10.0 / 2;
        add_caption(m, i, text + " (part)", t0, t1);
      } else {
        add_caption(m, i, text, 0, 0);
      }
    }
    const char* split = i % 7 < 5 ? "train" : (i % 7 == 5 ? "val" : "test");
    m.splits[split].push_back(i);
    c.splits[split].push_back(i);
  }
  m.features.assign(size_t(m.offsets.back()) * dim, 0.5f);
  for (auto* v : {&m.mean, &m.mean_dataset, &m.mean_meta}) v->assign(dim, 0.0f);
  for (auto* v : {&m.std, &m.std_dataset, &m.std_meta}) v->assign(dim, 1.0f);
  c.vqvae_sha256 = std::string(64, '0');
  return d;
}

InstructPaths write_instruct_data(const InstructData& data, const std::string& dir) {
  InstructPaths p{dir + "/codes.h5", dir + "/motions.h5", fixture("llama/tokenizer.model"),
                  dir + "/instructions.h5"};
  write_motions(p.motions, data.motions);
  CodesFile codes = data.codes;
  codes.motions_sha256 = sha256_file(p.motions);
  write_codes(p.codes, codes);
  return p;
}

InstructOptions test_options() {
  InstructOptions o;
  o.min_span_codes = 3;
  return o;
}

namespace {

std::vector<int16_t> parse_codes(const std::string& s) {
  std::vector<int16_t> v;
  if (s.empty()) return v;
  size_t begin = 0;
  while (true) {
    size_t comma = s.find(',', begin);
    std::string piece = s.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    EXPECT_TRUE(std::regex_match(piece, std::regex("[0-9]+"))) << "'" << piece << "' in " << s;
    if (piece.empty() || piece.size() > 4) return v;
    v.push_back(int16_t(std::stoi(piece)));
    if (comma == std::string::npos) return v;
    begin = comma + 1;
  }
}

// The codes a caption covers, by the rule of docs/method.md#caption-pairing (0,0 = whole clip).
std::vector<int16_t> expected_codes(const InstructData& d, int32_t seq, int32_t caption) {
  const MotionsFile& m = d.motions;
  const CodesFile& c = d.codes;
  const int64_t len = c.length(seq);
  int64_t b = 0, e = len;
  if (!(m.caption_start[caption] == 0 && m.caption_end[caption] == 0)) {
    auto at = [&](double t) { return int64_t(std::floor((t * m.fps - c.start[seq]) / 4 + 1e-9)); };
    b = std::clamp<int64_t>(at(m.caption_start[caption]), 0, len);
    e = std::clamp<int64_t>(at(m.caption_end[caption]), b, len);
  }
  return {c.codes.begin() + c.offsets[seq] + b, c.codes.begin() + c.offsets[seq] + e};
}

bool is_subsequence(const std::vector<int16_t>& sub, const std::vector<int16_t>& all) {
  size_t j = 0;
  for (size_t i = 0; i < all.size() && j < sub.size(); ++i)
    if (all[i] == sub[j]) ++j;
  return j == sub.size();
}

}  // namespace

// keys_first "k1,..;s0;..;sK" -> s0,k1,s1,...,kK,sK; keys_then_motion "k1,..;s0;k1,s1;.."
// -> the runs joined, each after the first opening with its key; and the listed keys.
std::vector<int16_t> join_key_list(const std::string& answer, AnswerLayout layout, std::vector<int16_t>& keys) {
  std::vector<std::string> fields(1);
  for (char c : answer) {
    if (c == ';') fields.emplace_back();
    else fields.back() += c;
  }
  keys = parse_codes(fields[0]);
  EXPECT_EQ(fields.size(), keys.size() + 2) << answer;
  std::vector<int16_t> codes;
  for (size_t j = 1; j < fields.size(); ++j) {
    const std::vector<int16_t> run = parse_codes(fields[j]);
    if (j > 1 && j - 2 < keys.size()) {
      if (layout == AnswerLayout::KeysFirst) codes.push_back(keys[j - 2]);
      else EXPECT_TRUE(!run.empty() && run[0] == keys[j - 2]) << answer;
    }
    codes.insert(codes.end(), run.begin(), run.end());
  }
  return codes;
}

void check_round_trip(const InstructData& d, const InstructionsFile& f, const Tokenizer& tok,
                      const std::vector<TaskKind>& reversed, AnswerLayout key_layout) {
  int64_t checked = 0;
  for (const auto& [name, s] : f.splits) {
    for (int64_t i = 0; i < s.examples(); ++i) {
      const std::vector<int> ex(s.tokens.begin() + s.offsets[i], s.tokens.begin() + s.offsets[i + 1]);
      ASSERT_EQ(ex.front(), 1);
      ASSERT_EQ(ex.back(), 2);
      const std::string text = tok.decode({ex.begin() + 1, ex.end() - 1});
      const std::string prompt = tok.decode({ex.begin() + 1, ex.begin() + s.prompt_len[i]});
      ASSERT_EQ(prompt.substr(prompt.size() - 13), "### Response:");
      const size_t r = text.find("### Response:");
      ASSERT_NE(r, std::string::npos);
      const std::vector<int16_t> source = expected_codes(d, s.motion[i], s.caption[i]);
      const TaskKind task = TaskKind(s.task[i]);
      const std::string& caption = d.motions.caption_text[s.caption[i]];
      if (task == TaskKind::M2T) {  // the caption's codes in, the caption out
        ASSERT_EQ(text.substr(r + 13), caption) << name << " example " << i;
        std::smatch m;
        ASSERT_TRUE(std::regex_search(text, m, std::regex("### Input:\n<Motion Token>([0-9,]*)</Motion Token>\n")));
        ASSERT_EQ(parse_codes(m[1]), source) << name << " example " << i;
        ++checked;
        continue;
      }
      std::vector<int16_t> listed_keys;
      const bool split = key_layout != AnswerLayout::Time && task == TaskKind::Key;
      std::vector<int16_t> answer = split ? join_key_list(text.substr(r + 13), key_layout, listed_keys)
                                          : parse_codes(text.substr(r + 13));
      if (std::find(reversed.begin(), reversed.end(), task) != reversed.end())
        std::reverse(answer.begin(), answer.end());
      ASSERT_EQ(answer, source) << name << " example " << i;
      if (task_has_caption(task)) {
        ASSERT_NE(text.find("### Input:\n" + caption), std::string::npos);
      } else {
        ASSERT_NE(text.find("### Input:\n<Motion Token>"), std::string::npos) << name << " example " << i;
      }
      std::smatch m;
      const bool has_cond = std::regex_search(text, m, std::regex("<Motion Token>([0-9,]*)</Motion Token>"));
      ASSERT_EQ(has_cond, task != TaskKind::T2M);
      if (!has_cond) { ++checked; continue; }
      const std::vector<int16_t> cond = parse_codes(m[1]);
      if (task == TaskKind::Init) {
        EXPECT_EQ(cond, std::vector<int16_t>{source.front()});
      } else if (task == TaskKind::Last) {
        EXPECT_EQ(cond, std::vector<int16_t>{source.back()});
      } else if (task == TaskKind::Inbetween || task == TaskKind::InbetweenNoText) {
        EXPECT_EQ(cond, (std::vector<int16_t>{source.front(), source.back()}));
      } else if (task == TaskKind::Predict || task == TaskKind::PredictNoText) {
        ASSERT_LT(cond.size(), std::max<size_t>(2, source.size()));  // at most L - 1 of them
        EXPECT_TRUE(std::equal(cond.begin(), cond.end(), source.begin())) << name << " example " << i;
      }
      if (task == TaskKind::Key) {
        EXPECT_GE(cond.size(), std::min<size_t>(3, source.size()));
        EXPECT_LE(cond.size(), 5u);
        EXPECT_TRUE(is_subsequence(cond, source));
        if (split) {
          EXPECT_EQ(listed_keys, cond) << name << " example " << i;
        }
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

}  // namespace mg::test
