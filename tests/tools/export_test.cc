// SPDX-License-Identifier: MIT
// `motif export` round trip: every exported clip, read back with our own readers, has the source
// rig and the source rotations (to 1e-4) and root positions of the frames it names, on CMU
// ASF/AMC, CMU BVH and Bandai-Namco BVH inputs. Runs the real binary.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "motif/stream/bvh_reader.h"
#include "motif/stream/motion_file.h"
#include "support/test_data.h"

namespace {

namespace fs = std::filesystem;
const std::string kMotif = MOTIF_BIN;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CliRun {
  int code = -1;
  std::string err;
};

CliRun Motif(const std::vector<std::string>& args, const fs::path& work) {
  std::string cmd = Quote(kMotif);
  for (const auto& a : args) cmd += " " + Quote(a);
  const fs::path err = work / "stderr.txt";
  cmd += " > " + Quote((work / "stdout.txt").string()) + " 2> " + Quote(err.string());
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadAll(err)};
}

fs::path FreshDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("motif_export_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// min(|a - b|, |a + b|): q and -q are one rotation.
float QuatDistance(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

// Exports `files` and checks every clip against its source; returns the number of clips checked.
int ExportAndCompare(const std::vector<std::string>& files, const std::string& name) {
  const fs::path work = FreshDir(name);
  const fs::path out = work / "clips";
  std::vector<std::string> args = {"export"};
  args.insert(args.end(), files.begin(), files.end());
  args.insert(args.end(), {"-o", out.string(), "--json", (work / "mine.json").string()});
  const CliRun r = Motif(args, work);
  EXPECT_EQ(r.code, 0) << r.err;
  if (r.code != 0) return 0;

  const auto mine = nlohmann::json::parse(ReadAll(work / "mine.json"));
  const auto manifest = nlohmann::json::parse(ReadAll(out / "motifs.json"));
  EXPECT_EQ(manifest["format"], "motifstream.export/1");
  std::size_t expected = 0;
  for (const auto& g : mine["groups"]) expected += 1 + g[g.contains("occurrences") ? "occurrences" : "instances"].size();
  EXPECT_GT(mine["groups"].size(), 0u) << "nothing mined: the round trip would test nothing";
  EXPECT_EQ(manifest["clips"].size(), expected);

  std::vector<motif::Clip> sources;
  for (const auto& f : files) {
    auto c = motif::stream::ReadMotionFile(f);
    EXPECT_TRUE(c.ok()) << c.error().ToString();
    if (!c.ok()) return 0;
    sources.push_back(std::move(c).value());
  }
  int checked = 0;
  for (const auto& entry : manifest["clips"]) {
    const std::string file = entry["file"];
    SCOPED_TRACE(file);
    const motif::Clip& src = sources.at(entry["input"].get<std::size_t>());
    const auto start = entry["start"].get<std::size_t>(), end = entry["end"].get<std::size_t>();
    auto back = motif::stream::ReadBvhFile((out / file).string());
    EXPECT_TRUE(back.ok()) << back.error().ToString();
    if (!back.ok()) continue;
    const motif::Clip& c = *back;
    EXPECT_EQ(c.skeleton.names, src.skeleton.names);
    EXPECT_EQ(c.skeleton.parents, src.skeleton.parents);
    EXPECT_EQ(c.skeleton.offsets.size(), src.skeleton.offsets.size());
    if (c.skeleton.offsets.size() != src.skeleton.offsets.size()) continue;
    for (std::size_t k = 0; k < c.skeleton.offsets.size(); ++k) {
      EXPECT_LT((c.skeleton.offsets[k] - src.skeleton.offsets[k]).norm(), 1e-4f) << src.skeleton.names[k];
    }
    EXPECT_EQ(c.skeleton.end_site_parents, src.skeleton.end_site_parents);
    EXPECT_NEAR(c.fps, src.fps, 1e-6 * src.fps);
    EXPECT_EQ(c.frame_count(), end - start);
    if (c.frame_count() != end - start) continue;
    const auto joints = static_cast<std::size_t>(src.skeleton.joint_count());
    float worst = 0, worst_root = 0;
    for (std::size_t f = 0; f < c.frame_count(); ++f) {
      const auto a = c.Pose(f), b = src.Pose(start + f);
      for (std::size_t k = 0; k < joints; ++k) worst = std::max(worst, QuatDistance(a[k], b[k]));
      worst_root = std::max(worst_root, (c.root_positions[f] - src.root_positions[start + f]).norm());
    }
    EXPECT_LT(worst, 1e-4f) << "largest rotation difference";
    EXPECT_LT(worst_root, 1e-3f) << "largest root position difference";
    ++checked;
  }
  fs::remove_all(work);
  return checked;
}

TEST(Export, CmuAsfAmcRoundTrip) {
  const std::string d = motif::testing::TestDataDir();
  EXPECT_GT(ExportAndCompare({d + "/charleston1.amc", d + "/charleston2.amc"}, "asf"), 0);
}

TEST(Export, CmuBvhRoundTrip) {
  const std::string d = motif::testing::TestDataDir();
  EXPECT_GT(ExportAndCompare({d + "/131_01.bvh", d + "/131_02.bvh"}, "cmu_bvh"), 0);
}

// Bandai-Namco data is CC BY-NC: read from ../shared, never copied into the repository.
TEST(Export, BandaiNamcoBvhRoundTrip) {
  MOTIF_REQUIRE_SHARED_DATA();
  const std::string f = motif::testing::SharedPath("bandai-namco-1/bvh/dataset-1_walk_active_001.bvh");
  ASSERT_TRUE(fs::exists(f)) << f;
  EXPECT_GT(ExportAndCompare({f}, "bandai"), 0);
}

// Hips of Bandai-Namco carry the walk's translation in their own position channels, which Clip
// does not keep: the export copies motion values verbatim, so they survive.
TEST(Export, BvhKeepsEveryChannelValue) {
  const std::string d = motif::testing::TestDataDir();
  const fs::path work = FreshDir("verbatim");
  const CliRun r = Motif({"export", d + "/131_02.bvh", "-o", (work / "clips").string()}, work);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto manifest = nlohmann::json::parse(ReadAll(work / "clips" / "motifs.json"));
  ASSERT_FALSE(manifest["clips"].empty());
  const auto& first = manifest["clips"][0];
  const std::string text = ReadAll(work / "clips" / first["file"].get<std::string>());
  const std::string source = ReadAll(d + "/131_02.bvh");
  // The hierarchy is the source's, and the first motion line is the source's line `start`.
  const std::string hierarchy = source.substr(0, source.find("MOTION"));
  EXPECT_EQ(text.substr(0, hierarchy.size()), hierarchy);
  std::istringstream src(source.substr(source.find("Frame Time")));
  std::string line;
  std::getline(src, line);
  for (std::size_t i = 0; i <= first["start"].get<std::size_t>(); ++i) std::getline(src, line);
  std::istringstream exported(text.substr(text.find("Frame Time")));
  std::string exported_line;
  std::getline(exported, exported_line);
  std::getline(exported, exported_line);
  // Same numbers (the source separates them with tabs or several spaces, we with one space).
  std::istringstream a(line), b(exported_line);
  std::vector<std::string> ta, tb;
  for (std::string t; a >> t;) ta.push_back(t);
  for (std::string t; b >> t;) tb.push_back(t);
  EXPECT_EQ(ta, tb);
  fs::remove_all(work);
}

// `motif mine --export DIR --html PATH` writes what `motif export` and `motif report` write.
TEST(Export, MineWritesClipsAndPage) {
  const std::string d = motif::testing::TestDataDir();
  const fs::path work = FreshDir("mine_flags");
  const CliRun r = Motif({"mine", d + "/131_02.bvh", "--export", (work / "clips").string(), "--html",
                          (work / "page.html").string(), "--json", (work / "mine.json").string()}, work);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto mine = nlohmann::json::parse(ReadAll(work / "mine.json"));
  const auto manifest = nlohmann::json::parse(ReadAll(work / "clips" / "motifs.json"));
  ASSERT_GT(mine["groups"].size(), 0u);
  EXPECT_GT(manifest["clips"].size(), mine["groups"].size());
  const std::string page = ReadAll(work / "page.html");
  EXPECT_EQ(page.rfind("<!doctype html>", 0), 0u);
  EXPECT_NE(page.find("\"format\":\"motifstream.report/1\""), std::string::npos);
  EXPECT_EQ(page.find("@MOTIF_"), std::string::npos) << "a template placeholder was left unfilled";
  fs::remove_all(work);
}

TEST(Export, UnwritableFolderIsAnErrorAndWritesNothing) {
  const std::string d = motif::testing::TestDataDir();
  const fs::path work = FreshDir("unwritable");
  const fs::path blocker = work / "not_a_folder";
  std::ofstream(blocker) << "x";
  const CliRun r = Motif({"export", d + "/131_02.bvh", "-o", blocker.string()}, work);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("not_a_folder"), std::string::npos) << r.err;
  EXPECT_EQ(ReadAll(blocker), "x");
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(work)) entries += e.path().filename() != "stdout.txt" && e.path().filename() != "stderr.txt";
  EXPECT_EQ(entries, 1u) << "only the blocking file may remain";
  fs::remove_all(work);
}

}  // namespace
