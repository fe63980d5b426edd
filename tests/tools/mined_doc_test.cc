// SPDX-License-Identifier: MIT
// Reading the mine document for the report and the export: today's fields and those the result is
// gaining (an "occurrences" list, an exemplar given as an occurrence, an index or an id, distances).
#include "mined_doc.h"

#include <gtest/gtest.h>

namespace {

using motif::cli::ReadDocGroups;
using Json = nlohmann::ordered_json;

std::vector<motif::Clip> Clips(std::size_t frames0, std::size_t frames1, double fps) {
  std::vector<motif::Clip> clips(2);
  for (std::size_t i = 0; i < 2; ++i) {
    clips[i].fps = fps;
    clips[i].skeleton.names = {"root"};
    clips[i].skeleton.parents = {-1};
    clips[i].skeleton.offsets = {Eigen::Vector3f::Zero()};
    const std::size_t n = i == 0 ? frames0 : frames1;
    clips[i].root_positions.assign(n, Eigen::Vector3f::Zero());
    clips[i].rotations.assign(n, Eigen::Quaternionf::Identity());
  }
  return clips;
}

Json Occ(int input, int start, int end) { return {{"input", input}, {"start", start}, {"end", end}}; }

TEST(MinedDoc, TodaysDocumentTakesTheEarliestOccurrenceAsExemplar) {
  Json doc = {{"params", {{"fps", 120.0}}},
              {"groups", {{{"id", 3}, {"instances", {Occ(1, 50, 90), Occ(0, 10, 40)}}}}}};
  doc["groups"][0]["instances"][0]["global_start"] = 250;
  doc["groups"][0]["instances"][1]["global_start"] = 10;
  const auto clips = Clips(100, 100, 120);
  auto groups = ReadDocGroups(doc, clips);
  ASSERT_TRUE(groups.ok()) << groups.error().ToString();
  ASSERT_EQ(groups->size(), 1u);
  const auto& g = (*groups)[0];
  ASSERT_EQ(g.occurrences.size(), 2u);
  EXPECT_EQ(g.occurrences[0].input, 1);
  EXPECT_EQ(g.occurrences[0].start, 50u);
  EXPECT_EQ(g.occurrences[0].end, 90u);
  EXPECT_EQ(g.exemplar_index, 1);
}

TEST(MinedDoc, SmallestDistanceIsTheExemplarWithoutAnExemplarField) {
  Json doc = {{"groups", {{{"occurrences", {Occ(0, 0, 10), Occ(0, 20, 30), Occ(1, 0, 10)}}}}}};
  doc["groups"][0]["occurrences"][0]["distance"] = 0.4;
  doc["groups"][0]["occurrences"][1]["distance"] = 0.1;
  doc["groups"][0]["occurrences"][2]["distance"] = 0.3;
  auto groups = ReadDocGroups(doc, Clips(50, 50, 120));
  ASSERT_TRUE(groups.ok()) << groups.error().ToString();
  EXPECT_EQ((*groups)[0].exemplar_index, 1);
}

TEST(MinedDoc, ExemplarAsOccurrenceObjectIdOrIndex) {
  const auto clips = Clips(50, 50, 120);
  Json occs = {Occ(0, 0, 10), Occ(0, 20, 30), Occ(1, 5, 15)};
  for (int i = 0; i < 3; ++i) occs[static_cast<std::size_t>(i)]["id"] = 70 + i;
  struct Case {
    Json exemplar;
    int index;
  };
  for (const Case& c : {Case{Occ(1, 5, 15), 2}, Case{Json{{"id", 71}}, 1}, Case{Json(72), 2}, Case{Json(0), 0}}) {
    SCOPED_TRACE(c.exemplar.dump());
    Json doc = {{"groups", {{{"occurrences", occs}, {"exemplar", c.exemplar}}}}};
    auto groups = ReadDocGroups(doc, clips);
    ASSERT_TRUE(groups.ok()) << groups.error().ToString();
    EXPECT_EQ((*groups)[0].exemplar_index, c.index);
  }
  // An exemplar that is none of the occurrences is kept as its own span.
  Json doc = {{"groups", {{{"occurrences", occs}, {"exemplar", Occ(1, 30, 45)}}}}};
  auto groups = ReadDocGroups(doc, clips);
  ASSERT_TRUE(groups.ok()) << groups.error().ToString();
  EXPECT_EQ((*groups)[0].exemplar_index, -1);
  EXPECT_EQ((*groups)[0].exemplar.start, 30u);
  EXPECT_EQ((*groups)[0].exemplar.end, 45u);
}

// Inputs resampled to the first input's rate: frames map back to the clip's own rate.
TEST(MinedDoc, MinedFramesMapToSourceFrames) {
  Json doc = {{"params", {{"fps", 120.0}}}, {"groups", {{{"instances", {Occ(0, 40, 80), Occ(1, 10, 20)}}}}}};
  auto groups = ReadDocGroups(doc, Clips(50, 50, 60));
  ASSERT_TRUE(groups.ok()) << groups.error().ToString();
  EXPECT_EQ((*groups)[0].occurrences[0].start, 20u);
  EXPECT_EQ((*groups)[0].occurrences[0].end, 40u);
  EXPECT_EQ((*groups)[0].occurrences[1].start, 5u);
}

TEST(MinedDoc, RejectsWhatDoesNotMatchTheClips) {
  const auto clips = Clips(50, 50, 120);
  for (const Json& doc : {Json::object(), Json{{"groups", {{{"instances", Json::array()}}}}},
                          Json{{"groups", {{{"instances", {Occ(2, 0, 10)}}}}}},
                          Json{{"groups", {{{"instances", {Occ(0, 40, 90)}}}}}},
                          Json{{"groups", {{{"instances", {Occ(0, 10, 10)}}}}}},
                          Json{{"groups", {{{"instances", {{{"input", 0}, {"start", "a"}, {"end", 3}}}}}}}}}) {
    SCOPED_TRACE(doc.dump());
    auto groups = ReadDocGroups(doc, clips);
    ASSERT_FALSE(groups.ok());
    EXPECT_EQ(groups.error().message.rfind("mine document: ", 0), 0u) << groups.error().message;
  }
}

}  // namespace
