// SPDX-License-Identifier: MIT
// `motif export`: every motif's exemplar and occurrences as BVH clips, for animation tools.
#include "export.h"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string_view>

#include "motif/stream/bvh_reader.h"
#include "motif/stream/bvh_text.h"
#include "motif/stream/motion_file.h"
#include "motif/stream/text_scanner.h"

namespace motif::cli {

using Json = nlohmann::ordered_json;

namespace {

std::string Number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string MotionHeader(std::size_t frames, double fps) {
  return "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: " + Number(1.0 / fps) + "\n";
}

// Writes frame ranges of one input as BVH text.
class BvhCutter {
 public:
  virtual ~BvhCutter() = default;
  virtual std::string Cut(const SourceSpan& span) const = 0;
};

// A BVH source: its HIERARCHY text as it is, and its motion lines' values as they are, so
// channel orders, non-root translations (Bandai-Namco's Hips) and precision all survive.
class VerbatimCutter final : public BvhCutter {
 public:
  static Result<VerbatimCutter> Create(const std::string& path, const Clip& clip) {
    auto text = stream::ReadTextFile(path);
    if (!text.ok()) return text.error();
    auto h = stream::ParseBvhHierarchy(*text, path);
    if (!h.ok()) return h.error();
    VerbatimCutter c;
    c.text_ = std::make_unique<const std::string>(std::move(*text));
    const std::string& all = *c.text_;
    c.fps_ = clip.fps;
    c.channels_ = static_cast<std::size_t>(h->channel_count);
    stream::TextScanner s(all, path);
    std::string_view motion;
    while (auto t = s.Next()) {
      if (stream::EqualsIgnoreCase(*t, "MOTION")) {
        motion = *t;
        break;
      }
    }
    // "Frame Time: x" (or "Time:x") ends the header; values follow.
    bool time_seen = false;
    while (!motion.empty() && !time_seen) {
      auto t = s.Next();
      if (!t) break;
      const std::string lower = stream::ToLower(*t);
      if (lower.rfind("time:", 0) == 0) {
        time_seen = true;
        if (lower.size() == 5) s.Next();
      }
    }
    while (auto t = s.Next()) c.values_.push_back(*t);
    if (!time_seen || c.values_.size() != clip.frame_count() * c.channels_) {
      return Error{ErrorCode::kParse, "cannot locate the MOTION values for export", path, 0};
    }
    const std::size_t start = all.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;  // Blender reads no BOM
    c.hierarchy_ = std::string_view(all).substr(start, static_cast<std::size_t>(motion.data() - all.data()) - start);
    return c;
  }

  std::string Cut(const SourceSpan& span) const override {
    std::string out(hierarchy_);
    if (!out.empty() && out.back() != '\n') out += '\n';
    out += MotionHeader(span.end - span.start, fps_);
    for (std::size_t f = span.start; f < span.end; ++f) {
      for (std::size_t c = 0; c < channels_; ++c) {
        if (c > 0) out += ' ';
        out += values_[f * channels_ + c];
      }
      out += '\n';
    }
    return out;
  }

 private:
  std::unique_ptr<const std::string> text_;  // on the heap: the views below survive a move
  std::string_view hierarchy_;
  std::vector<std::string_view> values_;
  std::size_t channels_ = 0;
  double fps_ = 120;
};

// Any other source (ASF/AMC): the clip's skeleton and rotations through the BVH text encoder.
class EncodedCutter final : public BvhCutter {
 public:
  static Result<EncodedCutter> Create(const Clip& clip) {
    auto enc = BvhTextEncoder::Create(clip.skeleton);
    if (!enc.ok()) return enc.error();
    std::string_view skel = enc->skeleton_text();
    skel = skel.substr(0, skel.rfind("MOTION"));
    return EncodedCutter(clip, std::move(*enc), std::string(skel));
  }

  std::string Cut(const SourceSpan& span) const override {
    std::string out = hierarchy_ + MotionHeader(span.end - span.start, clip_->fps);
    std::vector<std::uint8_t> line;
    for (std::size_t f = span.start; f < span.end; ++f) {
      encoder_.EncodeFrame(*clip_, f, &line);
      out.append(line.begin(), line.end());
    }
    return out;
  }

 private:
  EncodedCutter(const Clip& clip, BvhTextEncoder enc, std::string hierarchy)
      : clip_(&clip), encoder_(std::move(enc)), hierarchy_(std::move(hierarchy)) {}
  const Clip* clip_;
  BvhTextEncoder encoder_;
  std::string hierarchy_;
};

Result<std::unique_ptr<BvhCutter>> MakeCutter(const std::string& path, const Clip& clip) {
  if (clip.format == "bvh") {
    auto c = VerbatimCutter::Create(path, clip);
    if (!c.ok()) return c.error();
    return std::unique_ptr<BvhCutter>(std::make_unique<VerbatimCutter>(std::move(*c)));
  }
  auto c = EncodedCutter::Create(clip);
  if (!c.ok()) return c.error();
  return std::unique_ptr<BvhCutter>(std::make_unique<EncodedCutter>(std::move(*c)));
}

}  // namespace

Result<std::vector<ExportedClip>> ExportMotifs(const Json& doc, std::span<const Clip> clips,
                                               std::span<const std::string> paths, const std::string& dir) {
  MOTIF_CHECK(clips.size() == paths.size(), "one path per clip");
  auto groups = ReadDocGroups(doc, clips);
  if (!groups.ok()) return groups.error();
  std::vector<std::unique_ptr<BvhCutter>> cutters(clips.size());
  for (std::size_t i = 0; i < clips.size(); ++i) {
    auto c = MakeCutter(paths[i], clips[i]);
    if (!c.ok()) return c.error();
    cutters[i] = std::move(*c);
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
      return Error{ErrorCode::kIo, "cannot create the export folder (" + ec.message() + ")", dir, 0};
    }
  }

  std::vector<ExportedClip> written;
  auto fail = [&written, &dir](const std::string& message) {
    std::error_code ignored;
    for (const ExportedClip& c : written) fs::remove(fs::path(dir) / c.file, ignored);
    return Error{ErrorCode::kIo, message, {}, 0};
  };
  Json manifest = {{"format", "motifstream.export/1"}, {"clips", Json::array()}};
  std::string err;
  for (const DocGroup& g : *groups) {
    const int id = g.json->value("id", static_cast<int>(&g - groups->data()));
    for (int k = -1; k < static_cast<int>(g.occurrences.size()); ++k) {
      ExportedClip c;
      c.group = id;
      c.occurrence = k;
      c.span = k < 0 ? g.exemplar : g.occurrences[static_cast<std::size_t>(k)];
      char name[64];
      if (k < 0) {
        std::snprintf(name, sizeof name, "group%d_exemplar.bvh", id);
      } else {
        std::snprintf(name, sizeof name, "group%d_%02d.bvh", id, k + 1);
      }
      c.file = name;
      const auto in = static_cast<std::size_t>(c.span.input);
      if (!WriteFileAtomically((fs::path(dir) / c.file).string(), cutters[in]->Cut(c.span), &err)) return fail(err);
      written.push_back(c);
      manifest["clips"].push_back({{"file", c.file},
                                   {"group", c.group},
                                   {"occurrence", k < 0 ? Json(nullptr) : Json(k)},
                                   {"exemplar", k < 0 || k == g.exemplar_index},
                                   {"input", c.span.input},
                                   {"source", paths[in]},
                                   {"start", c.span.start},
                                   {"end", c.span.end},
                                   {"fps", clips[in].fps}});
    }
  }
  if (!WriteFileAtomically((fs::path(dir) / "motifs.json").string(), DumpJson(std::move(manifest), 2) + "\n", &err)) return fail(err);
  return written;
}

CLI::App* AddExportCommand(CLI::App& app, MineOptions* opts) {
  CLI::App* cmd = app.add_subcommand("export", "Mine files and write every motif as BVH clips");
  AddInputOptions(cmd, &opts->input);
  AddDetectorOptions(cmd, &opts->detector);
  cmd->add_option("-o,--output", opts->export_dir, "The folder to write (created when missing)")->required();
  cmd->add_option("--json", opts->json, "Also write the result as JSON to PATH ('-' = stdout)");
  cmd->add_option("--html", opts->html, "Also write the HTML report to PATH");
  return cmd;
}

}  // namespace motif::cli
