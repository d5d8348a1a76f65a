// bench_instruct [motions] [work_dir]: builds a synthetic codes.h5 + motions.h5 of
// HumanML3D's size (train 23,384 + val 1,460 motions, 10..49 codes, ~3 captions each, a
// third with spans), then times
//   baseline  bare SentencePiece: encode(prompt + answer) and encode(prompt) per example
//   builder   InstructionBuilder::build (render + condition + tokenize + pack), 1 and 2 threads
//   stage     run_instruct end to end (read, hash, build, write h5 + stats), 2 threads
// and prints examples/s with the ratio to the baseline.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/log.h"
#include "core/sha256.h"
#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/instruct/instruct.h"
#include "dataprep/instruct/instruct_inputs.h"
#include "dataprep/instruct/instruction_builder.h"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const char* const kWords[] = {"a", "person", "walks", "forward", "slowly", "then", "turns",
                              "left", "and", "jumps", "over", "something", "with", "both",
                              "arms", "raised", "the", "man", "kicks", "right", "leg"};

// One motion per clip, feature rows = 4L + crop (feature_dim 11: instruct reads no rows).
void write_dataset(int motions, const mg::InstructPaths& p) {
  mg::MotionsFile m;
  mg::CodesFile c;
  m.dataset = "synthetic";
  m.joints = 1;
  m.feature_dim = 11;
  m.offsets = {0};
  c.offsets = {0};
  uint32_t s = 12345;
  auto below = [&](int n) { s = s * 1664525u + 1013904223u; return int((s >> 8) % uint32_t(n)); };
  for (int i = 0; i < motions; ++i) {
    const int len = 10 + below(40), crop = below(4), rows = 4 * len + crop;
    m.ids.push_back(std::to_string(100000 + i).substr(1));
    m.offsets.push_back(m.offsets.back() + rows);
    c.ids.push_back(m.ids.back());
    c.motion.push_back(i);
    c.start.push_back(crop);
    for (int k = 0; k < len; ++k) c.codes.push_back(int16_t(below(512)));
    c.offsets.push_back(int64_t(c.codes.size()));
    for (int k = 0, n = 2 + below(3); k < n; ++k) {
      std::string text;
      for (int w = 0, nw = 6 + below(10); w < nw; ++w) text += std::string(w ? " " : "") + kWords[below(21)];
      const bool span = below(3) == 0;
      m.caption_text.push_back(text + ".");
      m.caption_tokens.push_back("");
      m.caption_motion.push_back(i);
      m.caption_start.push_back(span ? 0.5 : 0.0);
      m.caption_end.push_back(span ? rows / 20.0 : 0.0);
    }
    const char* split = i < motions * 23384 / 24844 ? "train" : "val";
    m.splits[split].push_back(i);
    c.splits[split].push_back(i);
  }
  m.features.assign(size_t(m.offsets.back()) * 11, 0.0f);
  for (auto* v : {&m.mean, &m.std, &m.mean_dataset, &m.std_dataset, &m.mean_meta, &m.std_meta}) v->assign(11, 1.0f);
  mg::write_motions(p.motions, m);
  c.vqvae_sha256 = std::string(64, '0');
  c.motions_sha256 = mg::sha256_file(p.motions);
  mg::write_codes(p.codes, c);
}

// Seconds to encode every example's two strings on one thread (the builder's floor).
double baseline_seconds(const mg::InstructionBuilder& b, const mg::Tokenizer& tok, int64_t* n) {
  mg::SplitStats unused;
  std::vector<mg::RenderedExample> texts;
  for (const mg::ExamplePlan& p : b.plan("train", unused)) texts.push_back(b.render(p));
  *n = int64_t(texts.size());
  const auto t0 = std::chrono::steady_clock::now();
  size_t sink = 0;
  for (const auto& t : texts) sink += tok.encode(t.prompt + t.answer).size() + tok.encode(t.prompt).size();
  const double s = seconds_since(t0);
  std::printf("(baseline encoded %zu tokens)\n", sink);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  mg::init_logging(-1, "warn");
  const int motions = argc > 1 ? std::atoi(argv[1]) : 24844;
  const std::string dir = argc > 2 ? argv[2] : "bench-instruct-work";
  std::filesystem::create_directories(dir);
  const char* fx = std::getenv("MOTIONGPT_FIXTURES");
  mg::InstructPaths p{dir + "/codes.h5", dir + "/motions.h5",
                      std::string(fx ? fx : MOTIONGPT_FIXTURES_DEFAULT) + "/llama/tokenizer.model",
                      dir + "/instructions.h5"};
  write_dataset(motions, p);
  mg::InstructOptions o;  // reference: t2m, init, last, key; one caption; spans honoured
  const mg::InstructInputs in = mg::load_instruct_inputs(o, p);
  const mg::Tokenizer tok(p.tokenizer);
  const mg::InstructionBuilder b(in.codes, in.captions, in.pairing, tok, o, 1234);

  int64_t n = 0;
  const double base = baseline_seconds(b, tok, &n);
  std::printf("%-44s %9s %9s %12s %8s\n", "case (train split)", "examples", "seconds", "examples/s", "x base");
  auto row = [&](const char* name, int64_t count, double s) {
    std::printf("%-44s %9lld %9.2f %12.0f %8.2f\n", name, (long long)count, s, count / s, (count / s) / (n / base));
  };
  row("baseline: SentencePiece encode x2, 1 thread", n, base);
  for (int threads : {1, 2}) {
    mg::SplitStats st;
    const auto t0 = std::chrono::steady_clock::now();
    b.build("train", threads, st);
    row(threads == 1 ? "InstructionBuilder::build, 1 thread" : "InstructionBuilder::build, 2 threads", st.kept(), seconds_since(t0));
  }
  const auto t0 = std::chrono::steady_clock::now();
  mg::InstructReport r = mg::run_instruct(o, p, 1234, 2, "");
  const double total = seconds_since(t0);
  std::printf("%-44s %9lld %9.2f %12.0f %8s   (train+val, incl. read/hash/write)\n",
              "run_instruct end to end, 2 threads", (long long)r.examples, total, r.examples / total, "-");
  return 0;
}
