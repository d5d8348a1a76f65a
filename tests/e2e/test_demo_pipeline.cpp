// `motiongpt pipeline run configs/demo.yaml` end to end: every stage's output opens in
// its own ecosystem's tools (h5py, numpy, Pillow, Chromium), the renders are valid images, a
// second run skips every stage, and the report shows what the demo must: the trained
// evaluator ranks real motions well, text is followed (R-Precision against real motions,
// FID against random codes) and the initial and last poses are honoured, captions name
// the motion's action family; evaluate on 2 ranks reports what 1 rank does.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "core/atomic_file.h"
#include "core/json.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

// The demo exactly as the README runs it, only in a scratch folder.
std::string demo_command(const std::string& work) {
  return test::motiongpt_bin() + " pipeline run " + test::source_dir() + "/configs/demo.yaml" +
         " --set run.work_dir=" + work;
}

TEST(DemoPipeline, RunsEndToEndAndSkipsWhenUpToDate) {
  MG_REQUIRE_PYTHON("numpy,h5py,PIL");
  test::TempDir dir;
  const std::string work = dir / "demo";
  auto first = test::run_command(demo_command(work));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const int key_candidates =
      YAML::LoadFile(test::source_dir() + "/configs/demo.yaml")["generate"]["key_candidates"].as<int>();

  // Every stage's output opens with the tools of its format.
  auto check = test::run_python(
      "import glob, json, h5py, numpy as np\nfrom PIL import Image\nw = '" + work + "'\n"
      "m = h5py.File(w + '/motions.h5', 'r')\n"
      "assert m.attrs['format'] == 'motiongpt.motions' and m['features'].shape[1] == 263\n"
      "assert m['offsets'].shape[0] == m['ids'].shape[0] + 1\n"
      "c = h5py.File(w + '/codes.h5', 'r')\nassert c['offsets'].shape[0] == c['ids'].shape[0] + 1\n"
      "i = h5py.File(w + '/instructions.h5', 'r')\nassert set(i['train']['task'][:]) == set(range(9))\n"
      "samples = sorted(glob.glob(w + '/generate/*/sample.json'))\nassert len(samples) == 9, samples\n"
      "for s in samples:\n"
      "    d = s[:-len('sample.json')]\n    info = json.load(open(s))\n"
      "    assert info['parsed'], info\n"
      "    assert info['candidates'] == (" + std::to_string(key_candidates) + " if info['task'] == 'key' else 1), info\n"
      "    assert 0 <= info['candidate'] < info['candidates'], info\n"
      "    j = np.load(d + 'joints.npy'); f = np.load(d + 'features.npy'); k = np.load(d + 'codes.npy')\n"
      "    assert j.shape == (4 * len(k), 22, 3) and f.shape == (4 * len(k), 263), (j.shape, f.shape)\n"
      "    g = Image.open(d + 'motion.gif'); assert g.n_frames == len(j)\n"
      "    Image.open(d + 'strip.png').load()\n"
      "    assert open(d + 'motion.bvh').read().startswith('HIERARCHY')\n"
      "    if info['task'] == 'm2t':\n"
      "        assert info['caption'] and open(d + 'caption.txt').read() == info['caption'] + '\\n', info\n"
      "r = json.load(open(w + '/evaluate/report.json'))\n"
      "print(json.dumps(r['pose_consistency']))\n");
  ASSERT_EQ(check.exit_code, 0) << check.output;
  EXPECT_TRUE(std::filesystem::exists(work + "/evaluate/report.md"));

  // What a user opens first: the curves as PNG, and both report.html pages in a real
  // browser (no console error or request, a player that advances and seeks back, the
  // first sample's joints as in its joints.npy), each under 5 MB.
  auto curves = test::run_python("from PIL import Image\nw = '" + work + "'\n"
                                 "for d in ('finetune', 'vqvae', 'evaluator'):\n"
                                 "    im = Image.open(w + '/' + d + '/loss.png'); im.load(); assert im.size[0] == 640, im.size\n");
  EXPECT_EQ(curves.exit_code, 0) << curves.output;
  Json index = Json::parse(read_file(work + "/generate/index.json"), "index.json");
  const std::string first_sample = index.as_array().at(0).at("dir").as_string();
  const std::string first_joints = first_sample + "/joints.npy";  // the work dir is absolute here
  auto generate_page = test::check_report_in_browser(work + "/generate/report.html",
                                                     "--max-bytes 5000000 --joints 0 1 '" + first_joints + "'");
  EXPECT_EQ(generate_page.exit_code, 0) << generate_page.output;
  auto evaluate_page = test::check_report_in_browser(work + "/evaluate/report.html", "--max-bytes 5000000");
  EXPECT_EQ(evaluate_page.exit_code, 0) << evaluate_page.output;
  RecordProperty("report_html_bytes", std::to_string(std::filesystem::file_size(work + "/evaluate/report.html")));

  // The paper's two claims on the demo's seed (docs/method.md#evaluation), as far as the
  // demo meets them: each check fails for a model that ignores its text or its initial or
  // last pose.
  Json report = Json::parse(read_file(work + "/evaluate/report.json"), "report.json");
  auto metric = [&](const std::string& row, const std::string& name) {
    for (const Json& r : report.at("motion_metrics").as_array())
      if (r.at("name").as_string() == row) return r.at("metrics").at(name).at("mean").as_double();
    ADD_FAILURE() << "no row " << row;
    return std::nan("");
  };
  // The demo's own evaluator ranks real test motions well above chance (3/32).
  Json evaluator = Json::parse(read_file(work + "/evaluator/report.json"), "evaluator report.json");
  const double evaluator_top3 = evaluator.at("real_motions").at("test").at("r_precision_top3").as_double();
  RecordProperty("evaluator_real_top3", std::to_string(evaluator_top3));
  EXPECT_GE(evaluator_top3, 0.6);
  // Text is followed: R-Precision at least half of the real motions', FID at most a third
  // of random codes'.
  const double real_top3 = metric("Real motion", "R-Precision top-3");
  const double text_top3 = metric("Text-only", "R-Precision top-3");
  const double text_fid = metric("Text-only", "FID"), random_fid = metric("Random codes", "FID");
  RecordProperty("text_only", "top-3 " + std::to_string(text_top3) + " (real " + std::to_string(real_top3) +
                                  "), FID " + std::to_string(text_fid) + " (random " + std::to_string(random_fid) + ")");
  EXPECT_GE(text_top3, 0.5 * real_top3);
  EXPECT_LE(text_fid, random_fid / 3);
  // Conditions: every task is measured, every answer parses, Recon with the condition is
  // below text-only and the condition codes are in at least 90% of answers (time-order key
  // answers, which do not use the keys: 19%). The initial and the last pose close at least
  // half of the gap to the VQ floor (92-99% measured), as do our in-betweening and
  // prediction tasks (63-82%). The key poses close 51% on this seed with the nine-task
  // demo's 16 key candidates (47% with 8; one answer per prompt, four tasks: 40%): the
  // bound of 40% leaves room for another CPU's arithmetic, which trains another model, and
  // still fails an answer that ignores its keys (README, "What this shows").
  std::set<std::string> tasks;
  for (const Json& t : report.at("pose_consistency").as_array()) {
    const std::string task = t.at("task").as_string();
    tasks.insert(task);
    const double cond = t.at("recon").at("mean").as_double();
    const double text = t.at("recon_text_only").at("mean").as_double();
    const double reproduced = t.at("condition_reproduced").at("mean").as_double();
    const double gap = t.at("gap_closed").at("mean").as_double();
    RecordProperty(task, "recon " + std::to_string(cond) + " vs text-only " + std::to_string(text) + ", reproduced " +
                             std::to_string(reproduced) + ", gap closed " + std::to_string(gap));
    EXPECT_TRUE(std::isfinite(cond) && std::isfinite(text) && std::isfinite(reproduced)) << task;
    EXPECT_EQ(t.at("parse_failures").as_int(), 0) << task;
    EXPECT_EQ(t.at("parse_failures_text_only").as_int(), 0) << task;
    EXPECT_LT(cond, text) << task;
    // The paper's three conditions are reproduced; ours (predict: a prefix of 20-40% of
    // the codes, in-betweening: the first and the last code) are measured by their Recon.
    const bool paper = task == "init" || task == "last" || task == "key";
    if (paper) {
      EXPECT_GE(reproduced, 0.9) << task;
    }
    EXPECT_GE(gap, task == "key" ? 0.4 : 0.5) << task;
  }
  EXPECT_EQ(tasks, (std::set<std::string>{"init", "last", "key", "inbetween", "predict", "predict_notext",
                                          "inbetween_notext"}));

  // Captioning (m2t): the demo's captions name the action family of the motion they
  // describe in at least 80% of the test motions (83% measured; chance: about 10%), and
  // score above nothing against the references.
  const Json& captions = report.at("captioning");
  const double family = captions.at("metrics").at("Family match").at("mean").as_double();
  const double bleu4 = captions.at("metrics").at("BLEU-4").at("mean").as_double();
  RecordProperty("captions", "family match " + std::to_string(family) + ", BLEU-4 " + std::to_string(bleu4));
  EXPECT_GE(family, 0.8);
  EXPECT_GT(bleu4, 0.0);
  EXPECT_FALSE(captions.at("samples").as_array().empty());

  // Nothing changed: every stage is skipped.
  auto second = test::run_command(demo_command(work));
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("everything is up to date"), std::string::npos) << second.output;
  EXPECT_EQ(second.output.find(": running"), std::string::npos) << second.output;

  // evaluate on 2 ranks (self-launched under mpirun) gives the report of 1 rank: the same
  // answers (every sample, reproduction rate and R-Precision exactly), the scores to float
  // rounding (the ranks' decoders and evaluators run on fewer threads). 4 key candidates
  // instead of the demo's 16 keep the choice among candidates in it, for less time.
  const std::string evaluate = test::motiongpt_bin() + " evaluate " + test::source_dir() + "/configs/demo.yaml" +
                               " --set run.work_dir=" + work +
                               " --set evaluate.repeats=2 --set evaluate.mm_texts=4 --set evaluate.mm_generations=10"
                               " --set evaluate.report_samples=64 --set 'evaluate.tasks=[init, last, key, m2t]'"
                               " --set generate.key_candidates=4";
  auto one = test::run_command(evaluate + " --set evaluate.output=evaluate_1rank");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  auto two = test::run_command(evaluate + " --set evaluate.output=evaluate_2ranks --set evaluate.ranks=2");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  auto samples = test::run_python("import json\nr = json.load(open('" + work + "/evaluate_2ranks/report.json'))\n"
                                  "assert len(r['samples']) == 3 * 64, len(r['samples'])\n"
                                  "assert len(r['captioning']['samples']) == 64\n");
  EXPECT_EQ(samples.exit_code, 0) << samples.output;
  auto same = test::run_command(test::python_exe() + " " + test::source_dir() + "/bench/evaluate/compare_reports.py " + work +
                                "/evaluate_1rank/report.json " + work + "/evaluate_2ranks/report.json");
  EXPECT_EQ(same.exit_code, 0) << same.output;
}

}  // namespace
}  // namespace mg
