#include "ann/ContentHash.h"

#include <gtest/gtest.h>

#include <string>

using mvr::ann::ContentHash;

TEST(AnnContentHash, MatchesPublishedXxh64Vectors) {
    EXPECT_EQ(ContentHash::of("", 0), 0xEF46DB3751D8E999ull);
    const std::string abc = "abc";
    EXPECT_EQ(ContentHash::of(abc.data(), abc.size()), 0x44BC2CF5AD770999ull);
    const std::string long39 = "Nobody inspects the spammish repetition";
    EXPECT_EQ(ContentHash::of(long39.data(), long39.size()), 0xFBCEA83C8A378BF1ull);
}

TEST(AnnContentHash, StreamingEqualsOneShot) {
    std::string s;
    for (int i = 0; i < 1000; ++i) s.push_back(char(i * 7 + 3));
    const std::uint64_t whole = ContentHash::of(s.data(), s.size(), 42);
    for (std::size_t piece : {1u, 3u, 31u, 32u, 33u, 100u}) {
        ContentHash h(42);
        for (std::size_t i = 0; i < s.size(); i += piece) h.update(s.data() + i, std::min(piece, s.size() - i));
        EXPECT_EQ(h.digest(), whole) << "piece " << piece;
    }
}
