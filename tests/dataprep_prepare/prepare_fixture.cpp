#include "tests/dataprep_prepare/prepare_fixture.h"

#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace mg::test {
namespace fs = std::filesystem;

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

void copy_file(const std::string& from, const std::string& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

void make_humanml3d_root(const std::string& root) {
  for (const char* d : {"joints", "new_joint_vecs", "texts"}) fs::create_directories(root + "/" + d);
  copy_file(fixture("humanml3d/new_joints/012314.npy"), root + "/joints/012314.npy");
  copy_file(fixture("humanml3d_early_2022/new_joints/000000.npy"), root + "/joints/000000.npy");
  copy_file(fixture("humanml3d/new_joint_vecs/012314.npy"), root + "/new_joint_vecs/012314.npy");
  copy_file(fixture("humanml3d_early_2022/new_joint_vecs/000000.npy"), root + "/new_joint_vecs/000000.npy");
  copy_file(fixture("humanml3d_early_2022/texts/000000.txt"), root + "/texts/000000.txt");
  // 012314 has 170 rows (169 from joints): one whole-clip caption, one segment of
  // rows [20, 100) (kept), one of rows [20, 30) (10 rows < 40: dropped).
  write_text(root + "/texts/012314.txt",
             "a person serves a tennis ball with the right hand.#a/DET person/NOUN serve/VERB#0.0#0.0\n"
             "the person tosses the ball.#the/DET person/NOUN toss/VERB#1.0#5.0\n"
             "a short bit.#a/DET#1.0#1.5\n");
  write_text(root + "/train.txt", "012314\n");
  write_text(root + "/val.txt", "000000\n");
  write_text(root + "/test.txt", "");
}

PrepareOptions layout_options(const std::string& root, const std::string& input) {
  PrepareOptions o;
  o.source = "humanml3d";
  o.root = root;
  o.input = input;
  return o;
}

std::string prepare_error(const PrepareOptions& o, const std::string& out) {
  try {
    run_prepare(o, out);
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2) << e.what();
    return e.what();
  }
  return "";
}

CommandResult prepare_cli(const std::string& work, const std::string& data_yaml) {
  const std::string cfg = work + "/config.yaml";
  write_text(cfg, "run:\n  name: t\n  work_dir: " + work + "\ndata:\n" + data_yaml);
  return run_command(motiongpt_bin() + " prepare --config " + cfg);
}

}  // namespace mg::test
