// The walks committed under data/ are what the procedural walker makes today
// (scripts/make-data.sh: 4 strides at 60 fps per preset style).
#include <filesystem>

#include <gtest/gtest.h>

#include "gaitspace/motion/motion.h"
#include "gaitspace/motion/procedural_walker.h"
#include "test_paths.h"

namespace gaitspace::motion {
namespace {

TEST(ShippedDataTest, EveryPresetIsShippedAndMatchesAFreshSynthesis) {
  for (const std::string& name : WalkStyleNames()) {
    const std::string path = testing::SourceDir() + "/data/walk_" + name + ".bvh";
    SCOPED_TRACE(path);
    ASSERT_TRUE(std::filesystem::exists(path)) << "run scripts/make-data.sh";
    Expected<Motion> shipped = ReadMotion(path);
    ASSERT_TRUE(shipped.ok()) << shipped.error();
    WalkOptions o;
    o.style = *WalkStyleByName(name);
    o.cycles = 4;
    o.fps = 60;
    Expected<Motion> fresh = SynthesizeWalk(o);
    ASSERT_TRUE(fresh.ok()) << fresh.error();
    std::string why;
    EXPECT_TRUE(shipped->skeleton.SameAs(fresh->skeleton, 1e-9, &why)) << why;
    ASSERT_EQ(shipped->clip.values.size(), fresh->clip.values.size());
    double worst = 0.0;
    for (size_t i = 0; i < fresh->clip.values.size(); ++i) {
      worst = std::max(worst, std::abs(shipped->clip.values[i] - fresh->clip.values[i]));
    }
    EXPECT_LT(worst, 1e-8) << "data/ is stale: run scripts/make-data.sh";
  }
}

}  // namespace
}  // namespace gaitspace::motion
