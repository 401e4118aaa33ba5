// slrender --shadowmap end to end: a map written and then used by a render, and each mistake in
// the camera reported with a usage status and nothing written.
#include <filesystem>

#include <gtest/gtest.h>

#include "tests/test_util.h"

using mortar::test::run;
using mortar::test::TempDir;

namespace {

const std::string kSlrender = std::string(MORTAR_BIN_DIR) + "/slrender";

}  // namespace

TEST(ShadowmapCli, WritesAMapThatAShadowspotReads) {
    TempDir dir;
    std::string out, err;
    const std::string map = dir.file("spot.tex");
    ASSERT_EQ(run(kSlrender + " --object sphere+plane --shadowmap shadowspot:from=0,4,0,to=0,-1,0,coneangle=0.8 --res 64 64 -o " + map,
                  &out, &err),
              0)
        << err;
    EXPECT_NE(out.find("wrote " + map + " (64x64 shadow map"), std::string::npos) << out;
    EXPECT_TRUE(std::filesystem::is_regular_file(map));
    // Only the map: no temporary file is left beside it.
    int files = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path)) ++files;
    EXPECT_EQ(files, 1);
    ASSERT_EQ(run(kSlrender + " matte --object sphere+plane --res 32 32 --light shadowspot:from=0,4,0,to=0,-1,0,shadowname=" + map +
                      " -o " + dir.file("lit.png"),
                  &out, &err),
              0)
        << err;
    EXPECT_EQ(err.find("warning"), std::string::npos) << err;
    // A map that is not there: one warning, and the image still written.
    ASSERT_EQ(run(kSlrender + " matte --object sphere+plane --res 32 32 --threads 2 --light shadowspot:from=0,4,0,to=0,-1,0,shadowname=" +
                      dir.file("none.tex") + " -o " + dir.file("unshadowed.png"),
                  &out, &err),
              0)
        << err;
    size_t first = err.find("cannot read shadow map");
    ASSERT_NE(first, std::string::npos) << err;
    EXPECT_EQ(err.find("cannot read shadow map", first + 1), std::string::npos) << err;
}

TEST(ShadowmapCli, ABadCameraIsAUsageErrorNamingWhatIsWrong) {
    TempDir dir;
    const std::string map = dir.file("m.tex");
    struct Case {
        std::string spec, says;
    } cases[] = {
        {"from=0,4,0", "needs both from=X,Y,Z and to=X,Y,Z"},
        {"from=0,4,0,to=0,0", "to takes 3 numbers but was given 2 values"},
        {"from=0,4,0,to=0,0,0,fov=x", "fov: 'x' is not a number"},
        {"from=0,4,0,to=0,0,0,size=3", "unknown setting 'size'"},
        {"from=0,4,0,to=0,4,0", "the same point"},
        {"from=0,4,0,to=0,0,0,fov=200", "between 0 and 179 degrees"},
        {"from=0,4,0,to=0,0,0,ortho=-1", "positive half-width"},
        {"0,4,0", "is not name=value"},
    };
    for (const Case& c : cases) {
        std::string out, err;
        EXPECT_EQ(run(kSlrender + " --shadowmap " + c.spec + " -o " + map, &out, &err), 2) << c.spec;
        EXPECT_NE(err.find(c.says), std::string::npos) << c.spec << ": " << err;
        EXPECT_FALSE(std::filesystem::exists(map)) << c.spec;
    }
    std::string out, err;
    EXPECT_EQ(run(kSlrender + " --shadowmap from=0,4,0,to=0,0,0", &out, &err), 2);
    EXPECT_NE(err.find("needs -o FILE"), std::string::npos) << err;
    EXPECT_EQ(run(kSlrender + " --shadowmap from=0,4,0,to=0,0,0 -o " + dir.file("no/such/folder/m.tex"), &out, &err), 1);
    EXPECT_NE(err.find("does not exist"), std::string::npos) << err;
}
