// `motiongpt prepare` with data.source: amass on a folder of the user's own AMASS-style
// captures (no index.csv): one command to motions.h5, read back with h5py; a hostile
// archive in the folder stops it with exit code 2 naming the file and member, and no
// motions.h5 is left.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/dataprep_amass/amass_test_util.h"

namespace fs = std::filesystem;

namespace mg {
namespace {

struct Captures {
  test::TempDir dir{"amass_cli"};
  std::string config;
};

bool make_captures(Captures& c, bool mirror) {
  const std::string caps = c.dir / "captures";
  if (!test::make_body_model(c.dir / "male.npz", 1) || !test::make_body_model(c.dir / "female.npz", 2)) return false;
  fs::create_directories(caps + "/studio_a");
  int seed = 20;
  for (const char* name : {"studio_a/walk_01", "studio_a/wave_02", "jump_03"}) {
    const std::string gender = seed % 2 ? "female" : "male", compressed = (seed + 1) % 2 ? " --compressed" : "";
    if (!test::amass_reference("sequence " + caps + "/" + name + ".npz --frames 700 --fps 120 --gender " + gender +
                               " --seed " + std::to_string(seed) + compressed))
      return false;
    ++seed;
  }
  std::ofstream(c.dir / "captions.txt") << "studio_a_walk_01#a person walks to the left\n"
                                           "studio_a_wave_02#someone waves\njump_03#a person jumps\n";
  c.config = c.dir / "config.yaml";
  std::ofstream(c.config) << "run:\n  name: t\n  work_dir: " << c.dir / "work" << "\n"
                          << "data:\n  source: amass\n  mirror: " << (mirror ? "true" : "false") << "\n"
                          << "  amass:\n    dir: " << caps << "\n    captions: " << c.dir / "captions.txt" << "\n"
                          << "    male_model: " << c.dir / "male.npz" << "\n    female_model: "
                          << c.dir / "female.npz" << "\n";
  return true;
}

TEST(AmassCli, AFolderOfCapturesBecomesMotionsH5) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy,h5py");
  Captures c;
  ASSERT_TRUE(make_captures(c, true));
  const auto r = test::run_command(test::motiongpt_bin() + " prepare --config " + c.config);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto h = test::run_python(
      "import h5py\nf = h5py.File('" + c.dir / "work/motions.h5" + "', 'r')\n"
      "ids = [s.decode() for s in f['ids'][:]]\n"
      "print(f.attrs['dataset'], f['features'].shape, sorted(ids))\n"
      "caps = [s.decode() for s in f['captions/text'][:]]\n"
      "motion = list(f['captions/motion'][:])\n"
      "print(caps[motion.index(ids.index('Mstudio_a_walk_01'))])\n");
  ASSERT_EQ(h.exit_code, 0) << h.output;
  // 700 frames at 120 fps: every 6th, 117 frames, 116 feature rows each.
  EXPECT_NE(h.output.find("amass (696, 263) ['Mjump_03', 'Mstudio_a_walk_01', 'Mstudio_a_wave_02', 'jump_03', "
                          "'studio_a_walk_01', 'studio_a_wave_02']"),
            std::string::npos) << h.output;
  EXPECT_NE(h.output.find("a person walks to the right"), std::string::npos) << h.output;
}

TEST(AmassCli, BadInputStopsPrepareNamingTheFile) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy");
  Captures c;
  ASSERT_TRUE(make_captures(c, false));
  // A caption for a clip that is not there: found before any sequence is read.
  std::ofstream(c.dir / "captions.txt", std::ios::app) << "studio_b_run#a person runs\n";
  const auto r = test::run_command(test::motiongpt_bin() + " prepare --config " + c.config);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("captions.txt: data.amass.captions: caption id 'studio_b_run'"), std::string::npos)
      << r.output;
  std::ofstream(c.dir / "captions.txt") << "jump_03#a person jumps\n";
  // A hostile archive: its first 150 pose values only.
  const auto w = test::run_python("import numpy as np\n"
                                  "z = np.load('" + c.dir / "captures/jump_03.npz" + "')\n"
                                  "m = {k: z[k] for k in z.files}\nm['poses'] = m['poses'][:, :150]\n"
                                  "np.savez('" + c.dir / "captures/jump_03.npz" + "', **m)\n");
  ASSERT_EQ(w.exit_code, 0) << w.output;
  const auto r2 = test::run_command(test::motiongpt_bin() + " prepare --config " + c.config);
  EXPECT_EQ(r2.exit_code, 2) << r2.output;
  EXPECT_NE(r2.output.find("jump_03.npz:poses.npy: shape"), std::string::npos) << r2.output;
  EXPECT_FALSE(fs::exists(c.dir / "work/motions.h5"));
}

}  // namespace
}  // namespace mg
