// caption_family against the generator's own truth: every caption of every clip names the
// family the clip was generated from (its id prefix).
#include <gtest/gtest.h>

#include <map>

#include "dataprep/synthetic/caption_family.h"
#include "dataprep/synthetic/synthetic.h"

namespace mg {
namespace {

TEST(CaptionFamily, EverySyntheticCaptionNamesItsClipsFamily) {
  SyntheticOptions o;
  o.clips_per_family = 60;  // enough draws to reach every paraphrase and parameter
  o.seed = 11;
  std::map<std::string, int64_t> captions;
  for (const RawClip& c : generate_synthetic(o)) {
    const std::string family = c.id.substr(0, c.id.rfind('_'));
    for (const Caption& cap : c.captions) {
      EXPECT_EQ(caption_family(cap.text), family) << c.id << ": " << cap.text;
      ++captions[family];
    }
  }
  EXPECT_EQ(captions.size(), synthetic_families().size());
}

TEST(CaptionFamily, FirstFamilyNamedWinsAndNoneIsEmpty) {
  EXPECT_EQ(caption_family("A person RUNS while turning left."), "run");
  EXPECT_EQ(caption_family("someone side-steps 3 times toward the left."), "sidestep");
  EXPECT_EQ(caption_family("a person lifts their right arm and waves it twice."), "wave");
  EXPECT_EQ(caption_family("a person stands still."), "");
  EXPECT_EQ(caption_family(""), "");
}

}  // namespace
}  // namespace mg
