// Did-you-mean: the nearest name within a typo's distance, and none for words that are not
// near anything.
#include <gtest/gtest.h>

#include <array>
#include <string_view>

#include "geometry/suggest.h"

namespace lw {
namespace {

constexpr std::array<std::string_view, 6> kStyles{"toon", "gooch", "hatch", "pixel", "flat", "diffuse"};

TEST(Suggest, OneEditOfAShortWordFindsIt) {
  EXPECT_EQ(nearest_name("gooc", kStyles), "gooch");   // a letter dropped
  EXPECT_EQ(nearest_name("tooon", kStyles), "toon");   // one added
  EXPECT_EQ(nearest_name("hetch", kStyles), "hatch");  // one changed
  EXPECT_EQ(nearest_name("falt", kStyles), "flat");    // two swapped: one edit
}

TEST(Suggest, LongerWordsAllowAboutOneEditInThree) {
  constexpr std::array<std::string_view, 3> options{"--style", "--samples", "--hidden"};
  EXPECT_EQ(nearest_name("--stlye", options), "--style");
  EXPECT_EQ(nearest_name("--smaples", options), "--samples");
  EXPECT_EQ(nearest_name("--hiden", options), "--hidden");
}

TEST(Suggest, FarWordsGetNoSuggestion) {
  EXPECT_EQ(nearest_name("watercolour", kStyles), "");
  EXPECT_EQ(nearest_name("cel", kStyles), "");
  EXPECT_EQ(nearest_name("", kStyles), "");
  EXPECT_EQ(did_you_mean("watercolour", kStyles), "");
  EXPECT_EQ(did_you_mean("gooc", kStyles), "; did you mean 'gooch'?");
}

TEST(Suggest, TheNearestOfSeveralWins) {
  constexpr std::array<std::string_view, 3> views{"front", "back", "top"};
  EXPECT_EQ(nearest_name("fron", views), "front");
  EXPECT_EQ(nearest_name("bak", views), "back");
  EXPECT_EQ(nearest_name("tp", views), "top");
}

}  // namespace
}  // namespace lw
