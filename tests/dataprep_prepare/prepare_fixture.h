#pragma once
// Helpers of the prepare tests: a small HumanML3D-layout folder made from the real
// fixtures, option presets, and running prepare in-process or through the CLI.
#include <string>
#include <vector>

#include "dataprep/h5/motions_file.h"
#include "dataprep/prepare/prepare.h"
#include "tests/common/test_env.h"

namespace mg::test {

void write_text(const std::string& path, const std::string& text);
void copy_file(const std::string& from, const std::string& to);

// <root>/{train,val,test}.txt, joints/ (new_joints of 012314 and 000000, as raw joints),
// new_joint_vecs/ (the released features), texts/ (000000 real, 012314 hand-made).
// train: 012314, val: 000000, test: empty.
void make_humanml3d_root(const std::string& root);

PrepareOptions layout_options(const std::string& root, const std::string& input);

// Runs prepare; returns the mg::Error text ("" on success), checks exit code 2 on error.
std::string prepare_error(const PrepareOptions& o, const std::string& out);

// `motiongpt prepare` with a config written from `data_yaml` (the lines under data:)
// and run.work_dir = `work`; returns the command result.
CommandResult prepare_cli(const std::string& work, const std::string& data_yaml);

}  // namespace mg::test
