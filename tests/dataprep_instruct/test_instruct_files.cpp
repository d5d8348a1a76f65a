// The outputs as others read them: the stats JSON adds up, max_seq_len drops whole
// examples, and h5py opens instructions.h5 with the documented layout and dtypes.
#include <filesystem>

#include "core/atomic_file.h"
#include "core/json.h"
#include "dataprep/h5/instructions_file.h"
#include "tests/common/test_env.h"
#include "tests/dataprep_instruct/instruct_test_data.h"

namespace mg {
namespace {

TEST(InstructFiles, StatsReportAddsUp) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir;
  InstructPaths p = test::write_instruct_data(test::make_instruct_data(40), dir.path());
  InstructOptions o = test::test_options();
  InstructReport rep = run_instruct(o, p, 5, 2, "");
  EXPECT_EQ(rep.stats_path, dir / "instructions.stats.json");
  Json j = Json::parse(read_file(rep.stats_path), rep.stats_path);
  InstructionsFile f = read_instructions(p.output);
  for (const char* split : {"train", "val"}) {
    const Json& s = j.at("splits").at(split);
    const InstructionSplit& d = f.splits[split];
    EXPECT_EQ(s.at("examples").as_int(), d.examples());
    int64_t by_task = 0;
    for (const auto& [task, n] : s.at("examples_by_task").as_object()) {
      by_task += n.as_int();
      int64_t in_file = 0;
      for (uint8_t t : d.task) in_file += task_name(TaskKind(t)) == task;
      EXPECT_EQ(n.as_int(), in_file) << task;
    }
    EXPECT_EQ(by_task, d.examples());
    EXPECT_EQ(s.at("dropped_too_long").as_int(), 0);
    EXPECT_EQ(s.at("tokens").at("total").as_int(), d.offsets.back());
    int64_t max_len = 0, hist = 0;
    for (int64_t i = 0; i < d.examples(); ++i) max_len = std::max(max_len, d.length(i));
    EXPECT_EQ(s.at("tokens").at("max").as_int(), max_len);
    for (const Json& n : s.at("token_histogram").at("counts").as_array()) hist += n.as_int();
    EXPECT_EQ(hist, d.examples());
    // LLaMA digits: a code is 1-3 digit tokens plus a comma (about 3.8 per code,
    // docs/method.md#token-sequences).
    const double tpc = s.at("tokens_per_code").as_double();
    EXPECT_GT(tpc, 3.0);
    EXPECT_LT(tpc, 4.0);
  }
}

TEST(InstructFiles, MaxSeqLenDropsAndCountsNeverCuts) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir;
  InstructPaths p = test::write_instruct_data(test::make_instruct_data(40), dir.path());
  InstructOptions o = test::test_options();
  InstructReport full = run_instruct(o, p, 5, 1, "");
  o.max_seq_len = 200;
  InstructReport cut = run_instruct(o, p, 5, 1, "");
  InstructionsFile f = read_instructions(p.output);
  int64_t kept = 0, dropped = 0;
  for (const auto& [name, s] : cut.stats.splits) {
    kept += s.kept();
    dropped += s.dropped();
    for (int64_t i = 0; i < f.splits[name].examples(); ++i) {
      EXPECT_LE(f.splits[name].length(i), 200);
      EXPECT_EQ(f.splits[name].tokens[f.splits[name].offsets[i + 1] - 1], 2);  // EOS kept
    }
  }
  EXPECT_GT(dropped, 0);
  EXPECT_GT(kept, 0);
  EXPECT_EQ(kept + dropped, full.examples);
}

TEST(InstructFiles, H5pyReadsTheDocumentedLayout) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy,h5py");
  test::TempDir dir;
  InstructPaths p = test::write_instruct_data(test::make_instruct_data(30), dir.path());
  InstructOptions o = test::test_options();
  o.tasks = {"t2m", "init", "last", "key", "inbetween"};
  run_instruct(o, p, 11, 2, "instruct: {}");
  const std::string code = R"PY(
import h5py, numpy as np, sys
f = h5py.File(sys.argv[1] if len(sys.argv) > 1 else ")PY" + p.output + R"PY(", "r")
a = f.attrs
def s(x): return x.decode() if isinstance(x, bytes) else str(x)
assert s(a["format"]) == "motiongpt.instructions", a["format"]
assert int(a["version"]) == 1 and int(a["template_version"]) == 1
assert s(a["tokenizer_sha256"]) == "9e556afd44213b6bd1be2b850ebbbd98f5481437a8021afaf58ee7fb1818d347"
assert int(a["seed"]) == 11 and int(a["max_seq_len"]) == 512
assert int(a["bos_id"]) == 1 and int(a["eos_id"]) == 2 and int(a["vocab_size"]) == 32000
assert len(s(a["codes_sha256"])) == 64 and len(s(a["motions_sha256"])) == 64
assert s(a["config"]) == "instruct: {}"
assert sorted(f.keys()) == ["train", "val"], list(f.keys())
for name in f:
    g = f[name]
    assert sorted(g.keys()) == ["caption", "motion", "offsets", "prompt_len", "task", "tokens"]
    tok, off, pl = g["tokens"][:], g["offsets"][:], g["prompt_len"][:]
    assert tok.dtype == np.int32 and off.dtype == np.int64 and pl.dtype == np.int32
    assert g["task"].dtype == np.uint8 and g["motion"].dtype == np.int32 and g["caption"].dtype == np.int32
    n = len(pl)
    assert n > 0 and off.shape == (n + 1,) and off[0] == 0 and off[-1] == len(tok)
    for k in ("task", "motion", "caption"): assert g[k].shape == (n,)
    lengths = np.diff(off)
    assert (lengths <= 512).all() and (pl >= 1).all() and (pl < lengths - 1).all()
    assert (tok[off[:-1]] == 1).all() and (tok[off[1:] - 1] == 2).all()
    assert set(np.unique(g["task"][:]).tolist()) == {0, 1, 2, 3, 4}
print("ok", sum(len(f[k]["prompt_len"]) for k in f))
)PY";
  test::CommandResult r = test::run_python(code);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ok "), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mg
