// Malformed and hostile .npz archives and AMASS members: each is refused with exit code 2
// (BadInput), naming the file and the member or field; nothing is extracted to disk.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "dataprep/amass/amass_sequence.h"
#include "dataprep/amass/body_model.h"
#include "dataprep/npy/npz.h"
#include "tests/dataprep_amass/amass_test_util.h"

namespace mg {
namespace {

// Writes the archives of kCases into `dir` with Python's zipfile/numpy (their own tools).
const char* kMakeHostile = R"PY(
import io, os, sys, zipfile
import numpy as np
d = sys.argv[1]
T = 30
good = dict(poses=np.zeros((T, 156)), trans=np.zeros((T, 3)), betas=np.zeros(16),
            gender=np.array('male'), mocap_framerate=np.array(60.0))
def npy(a):
    b = io.BytesIO(); np.save(b, a, allow_pickle=True); return b.getvalue()
def archive(name, members, method=zipfile.ZIP_STORED):
    with zipfile.ZipFile(os.path.join(d, name), 'w', method) as z:
        for k, v in members:
            z.writestr(k, v if isinstance(v, bytes) else npy(v))
def seq(**change):
    m = dict(good); m.update(change)
    return [(k + '.npy', v) for k, v in m.items() if v is not None]
np.savez(os.path.join(d, 'good.npz'), **good)
raw = open(os.path.join(d, 'good.npz'), 'rb').read()
open(os.path.join(d, 'truncated.npz'), 'wb').write(raw[:len(raw) // 2])
open(os.path.join(d, 'text.npz'), 'w').write('poses,trans\n1,2\n')
crc = bytearray(raw); crc[200] ^= 0xFF; open(os.path.join(d, 'crc.npz'), 'wb').write(bytes(crc))
archive('int_poses.npz', seq(poses=np.zeros((T, 156), dtype=np.int64)))
archive('smplx.npz', seq(poses=np.zeros((T, 165))))
archive('short_trans.npz', seq(trans=np.zeros((T - 1, 3))))
archive('no_trans.npz', seq(trans=None))
nan = np.zeros((T, 156)); nan[17, 40] = np.nan
archive('nan.npz', seq(poses=nan))
archive('robot.npz', seq(gender=np.array('robot')))
archive('pickled.npz', seq(gender=np.array({'g': 'male'}, dtype=object)))
archive('slow.npz', seq(mocap_framerate=np.array(12.5)))
archive('traversal.npz', seq() + [('../../evil.npy', npy(np.zeros(3)))])
archive('folder.npz', [('sub/' + k, v) for k, v in seq()])
archive('dupe.npz', seq() + [('poses.npy', npy(np.zeros((T, 156))))])
archive('notnpy.npz', seq() + [('readme.txt', b'hello')])
garbled = npy(np.zeros((T, 156))); garbled = garbled[:10] + b'{descr' + garbled[16:]
archive('garbled.npz', seq(poses=garbled))
# 160 MiB of zeros deflate to a few hundred kB: a bomb by ratio, with a valid header.
rows = 20 * 1024 * 1024 // 156
h = io.BytesIO()
np.lib.format.write_array_header_1_0(h, {'descr': '<f8', 'fortran_order': False, 'shape': (rows, 156)})
header, body = h.getvalue(), bytes(rows * 156 * 8)
archive('bomb.npz', seq(poses=header + body), zipfile.ZIP_DEFLATED)
)PY";

struct HostileCase {
  const char* file;
  const char* member;  // expected in the message besides the file ("" = none)
  const char* says;
};

const HostileCase kCases[] = {
    {"truncated.npz", "", "not a readable .npz"},
    {"text.npz", "", "not a readable .npz"},
    {"crc.npz", "poses.npy", "CRC"},
    {"int_poses.npz", "poses.npy", "float32 or float64"},
    {"smplx.npz", "poses.npy", "SMPL-X"},
    {"short_trans.npz", "trans.npy", "the frames of poses"},
    {"no_trans.npz", "trans", "no member 'trans.npy'"},
    {"nan.npz", "poses.npy", "NaN/Inf at frame 17"},
    {"robot.npz", "gender.npy", "'robot'"},
    {"pickled.npz", "gender.npy", "pickled object array"},
    {"slow.npz", "mocap_framerate.npy", "below the 20 fps"},
    {"traversal.npz", "../../evil.npy", "not a plain"},
    {"folder.npz", "sub/poses.npy", "not a plain"},
    {"dupe.npz", "member", "same name"},
    {"notnpy.npz", "readme.txt", "not a plain"},
    {"garbled.npz", "poses.npy", "garbled .npy header"},
    {"bomb.npz", "poses.npy", "zip bomb"},
};

TEST(NpzArchive, HostileArchivesAreRefusedNamingFileAndMember) {
  MG_REQUIRE_PYTHON("numpy");
  test::TempDir dir("npz");
  const std::string script = dir / "make.py";
  { FILE* f = fopen(script.c_str(), "w"); fputs(kMakeHostile, f); fclose(f); }
  const auto made = test::run_command(test::python_exe() + " " + script + " " + dir.path());
  ASSERT_EQ(made.exit_code, 0) << made.output;
  EXPECT_NO_THROW(read_amass_sequence(dir / "good.npz"));
  const auto before = std::distance(std::filesystem::directory_iterator(dir.path()), {});
  for (const HostileCase& c : kCases) {
    try {
      read_amass_sequence(dir / c.file);
      ADD_FAILURE() << c.file << " was accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.exit_code(), kExitBadInput) << what;
      EXPECT_NE(what.find(dir / c.file), std::string::npos) << what;
      EXPECT_NE(what.find(c.member), std::string::npos) << c.file << ": " << what;
      EXPECT_NE(what.find(c.says), std::string::npos) << c.file << ": " << what;
    }
  }
  // Nothing was written beside the archives (no member extracted, not even "evil.npy").
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), before);
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/../../evil.npy"));
}

TEST(NpzArchive, MembersReadAsNumpyWroteThem) {
  MG_REQUIRE_PYTHON("numpy");
  test::TempDir dir("npz");
  const auto r = test::run_python(
      "import numpy as np\n"
      "np.savez_compressed('" + dir / "a.npz" + "', x=np.arange(6, dtype=np.float32).reshape(2, 3),\n"
      "  k=np.array([[4294967295, 0], [0, 1]], dtype=np.uint32), s=np.array('f\\u00e9male'), b=np.array(b'male  '))\n");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  NpzArchive z(dir / "a.npz");
  EXPECT_EQ(z.keys(), (std::vector<std::string>{"x", "k", "s", "b"}));
  const NpyArray x = z.read_real("x", "test");
  EXPECT_EQ(x.shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(x.data[5], 5.0);
  EXPECT_EQ(z.read("k").data[0], 4294967295.0);
  EXPECT_EQ(z.read_text("s"), "f\xc3\xa9male");
  EXPECT_EQ(z.read_text("b"), "male  ");
  EXPECT_THROW(z.read("s"), Error);  // text is not numbers
}

TEST(BodyModel, BadModelsAreRefusedNamingTheMember) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy");
  test::TempDir dir("bm");
  ASSERT_TRUE(test::make_body_model(dir / "m.npz", 1));
  const std::pair<const char*, const char*> edits[] = {
      {"m['J_regressor'] = m['J_regressor'][:24]", "J_regressor.npy: shape: shape (24, 312)"},
      {"m['shapedirs'] = m['shapedirs'][:, :, :8]", "shapedirs.npy"},
      {"m['kintree_table'][0, 5] = 9", "joint 5 has parent 9"},
      {"m['kintree_table'] = m['kintree_table'].astype(float)", "must hold integers"},
      {"m['v_template'][3, 1] = np.inf", "v_template.npy: data"},
      {"del m['J_regressor']", "no member 'J_regressor.npy'"}};
  for (const auto& [edit, says] : edits) {
    const auto r = test::run_python("import numpy as np\nm = dict(np.load('" + dir / "m.npz" + "'))\n" + edit +
                                    "\nnp.savez('" + dir / "bad.npz" + "', **m)\n");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    try {
      load_body_model(dir / "bad.npz");
      ADD_FAILURE() << edit;
    } catch (const Error& e) {
      EXPECT_EQ(e.exit_code(), kExitBadInput);
      EXPECT_NE(std::string(e.what()).find("bad.npz"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << edit << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace mg
