#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/npy/npy.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/vqvae/decode.h"

namespace mg {
namespace {

// "12,7,400" -> codes; anything but comma-separated integers is an error.
std::vector<int64_t> parse_code_list(const std::string& text) {
  std::vector<int64_t> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t pos = 0;
    long long v = 0;
    try { v = std::stoll(item, &pos); } catch (...) { pos = 0; }
    if (pos == 0 || pos != item.size())
      throw bad_input("'" + item + "' is not an integer code").field("--codes");
    out.push_back(v);
  }
  return out;
}

std::vector<int64_t> codes_from_args(const StageArgs& a) {
  const std::string codes = a.get("codes"), file = a.get("codes-file"), id = a.get("id");
  if (!codes.empty() + !file.empty() != 1)
    throw bad_input("give exactly one of --codes and --codes-file").field("decode");
  if (!codes.empty()) {
    if (codes.size() > 4 && codes.substr(codes.size() - 4) == ".npy") {
      NpyArray arr = read_npy(codes);
      if (arr.shape.size() != 1 || arr.dtype.find('i') == std::string::npos)
        throw bad_input("expected a 1-D integer array, got dtype " + arr.dtype).file(codes);
      return std::vector<int64_t>(arr.data.begin(), arr.data.end());
    }
    return parse_code_list(codes);
  }
  if (id.empty()) throw bad_input("--codes-file needs --id").field("--id");
  CodesFile c = read_codes(file);
  for (int64_t i = 0; i < c.sequences(); ++i)
    if (c.ids[i] == id)
      return std::vector<int64_t>(c.codes.begin() + c.offsets[i], c.codes.begin() + c.offsets[i + 1]);
  throw bad_input("no sequence with id '" + id + "'").file(file).field("/ids");
}

}  // namespace

Stage make_decode_command() {
  Stage s;
  s.name = "decode";
  s.summary = "motion codes -> features and joints (.npy) with the VQ-VAE decoder";
  s.usage =
      "motiongpt decode (--codes 1,2,3 | --codes codes.npy | --codes-file codes.h5 --id ID)\n"
      "                 --output PREFIX [--config FILE]\n"
      "Looks up the codebook rows, runs the decoder (4 frames per code), de-normalizes\n"
      "with the /mean and /std of data.output (or --mean/--std .npy files) and recovers\n"
      "joints with recover_from_ric. Writes PREFIX_features.npy (T x D, float32) and\n"
      "PREFIX_joints.npy (T x J x 3, metres).";
  s.flags = {{"codes", "comma-separated codes, or a .npy file of integer codes", true, ""},
             {"codes-file", "a codes.h5 file (with --id)", true, ""},
             {"id", "sequence id in --codes-file", true, ""},
             {"mean", "Mean .npy (default: /mean of data.output)", true, ""},
             {"std", "Std .npy (default: /std of data.output)", true, ""},
             {"output", "output prefix", true, "decoded"}};
  s.run = [](const Config& c, const StageArgs& a) {
    std::vector<int64_t> codes = codes_from_args(a);
    std::vector<float> mean, std;
    if (a.get("mean").empty() != a.get("std").empty())
      throw bad_input("give both --mean and --std, or neither").field("decode");
    if (!a.get("mean").empty()) {
      mean = read_npy_f32(a.get("mean"));
      std = read_npy_f32(a.get("std"));
    } else {
      const MotionsFile m = read_motions_index(c.in_work_dir(c.data.output));
      mean = m.mean;
      std = m.std;
    }
    DecodedMotion d = decode_motion(c.in_work_dir(c.vqvae.weights), c.vqvae.model, codes, mean, std,
                                    c.run.device);
    const std::string prefix = a.get("output");
    const auto parent = std::filesystem::path(prefix).parent_path();
    if (!parent.empty()) make_dirs(parent.string());
    write_npy_f32(prefix + "_features.npy", d.features.data(), {d.frames, d.feature_dim});
    write_npy_f32(prefix + "_joints.npy", d.positions.data(), {d.frames, d.joints, 3});
    spdlog::info("decode: {} codes -> {} frames -> {}_features.npy, {}_joints.npy", codes.size(),
                 d.frames, prefix, prefix);
    return 0;
  };
  return s;
}

}  // namespace mg
