#include "IoTestUtil.h"

#include "core/io/EmbeddingIO.h"
#include "core/io/Npy.h"
#include "core/io/Png.h"
#include "core/io/VolumeIO.h"

namespace mvr::io::test {
namespace {

class AtomicWriteIo : public IoTest {};

// Every writer, aimed at `target`; each must throw and leave the folder as it was.
void writeEach(const fs::path& target, const std::string& ext) {
    const Volume v = sampleVolume({2, 2, 2}, 2);
    const Embedding e({1.f, 2.f}, "e");
    Image8 img;
    img.width = img.height = 1;
    img.rgba = {1, 2, 3, 4};
    const std::vector<std::uint8_t> mask(8, 1);
    if (ext == ".nrrd" || ext == ".nii" || ext == ".nii.gz" || ext == ".raw") writeVolume(v, target);
    else if (ext == ".npy") writeEmbedding(e, target);
    else if (ext == ".csv" || ext == ".f32") writeEmbedding(e, target);
    else if (ext == ".png") writePng(target, img);
    else if (ext == ".mask.npy") writeMaskNpy(mask, {2, 2, 2}, target);
}

const std::vector<std::string> kExtensions = {".nrrd", ".nii", ".nii.gz", ".raw", ".npy", ".csv", ".f32", ".png", ".mask.npy"};

TEST_F(AtomicWriteIo, MissingFolderThrowsAndLeavesNothing) {
    for (const auto& ext : kExtensions) {
        SCOPED_TRACE(ext);
        const fs::path target = path("no_such_dir") / ("out" + ext);
        EXPECT_ANY_THROW(writeEach(target, ext));
        EXPECT_TRUE(entries().empty());
    }
}

TEST_F(AtomicWriteIo, TargetThatIsAFolderThrowsAndLeavesNoTempFile) {
    for (const auto& ext : kExtensions) {
        SCOPED_TRACE(ext);
        const fs::path target = path("out" + ext);
        fs::create_directory(target);
        EXPECT_ANY_THROW(writeEach(target, ext));
        EXPECT_TRUE(fs::is_directory(target));
        EXPECT_EQ(entries(), std::vector<std::string>{"out" + ext}) << "a temporary file was left behind";
        fs::remove(target);
    }
}

TEST_F(AtomicWriteIo, SuccessfulWritesLeaveOnlyTheTargets) {
    for (const auto& ext : kExtensions) writeEach(path("out" + ext), ext);
    std::vector<std::string> want;
    for (const auto& ext : kExtensions) want.push_back("out" + ext);
    want.push_back("out.raw.json");
    std::sort(want.begin(), want.end());
    EXPECT_EQ(entries(), want);
}

TEST_F(AtomicWriteIo, OverwriteReplacesWholeFile) {
    writeVolume(sampleVolume({8, 8, 8}, 4), path("v.nrrd"));
    const Volume small = sampleVolume({2, 1, 1}, 1);
    writeVolume(small, path("v.nrrd"));
    expectSameVolume(small, readVolume(path("v.nrrd")));
    EXPECT_EQ(entries(), std::vector<std::string>{"v.nrrd"});
}

TEST_F(AtomicWriteIo, EmptyVolumeIsNotWritten) {
    EXPECT_THROW(writeVolume(Volume(), path("e.nrrd")), std::invalid_argument);
    EXPECT_TRUE(entries().empty());
}

} // namespace
} // namespace mvr::io::test
