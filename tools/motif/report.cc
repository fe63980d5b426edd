// SPDX-License-Identifier: MIT
// `motif report`: one self-contained HTML page (timelines, animated stick figures, match
// overview) from a mining result and the clips it was mined from. The page's HTML and JS are
// embedded at build time (report_page.html, report_page.js); this file only prepares the data.
#include "report.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string_view>

#include "common.h"
#include "mined_doc.h"
#include "report_assets.h"

namespace motif::cli {

using Json = nlohmann::ordered_json;

namespace {

std::string Base64(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t v = std::uint32_t{bytes[i]} << 16;
    if (i + 1 < bytes.size()) v |= std::uint32_t{bytes[i + 1]} << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// Little-endian, as the page's typed arrays read them on every current browser platform.
void PutF32(std::vector<std::uint8_t>* out, float v) {
  std::uint32_t u = 0;
  std::memcpy(&u, &v, sizeof u);
  for (int s = 0; s < 32; s += 8) out->push_back(static_cast<std::uint8_t>(u >> s));
}
void PutI16(std::vector<std::uint8_t>* out, float v) {
  const auto q = static_cast<std::int16_t>(std::lround(std::clamp(v, -1.0f, 1.0f) * 32767.0f));
  const auto u = static_cast<std::uint16_t>(q);
  out->push_back(static_cast<std::uint8_t>(u));
  out->push_back(static_cast<std::uint8_t>(u >> 8));
}

struct Range {
  std::size_t start, end;
};

// Frame ranges of one input that the page shows, merged where they overlap or nearly touch.
std::vector<Range> MergedRanges(std::vector<Range> r, std::size_t gap) {
  std::sort(r.begin(), r.end(), [](const Range& a, const Range& b) { return a.start < b.start; });
  std::vector<Range> out;
  for (const Range& x : r) {
    if (!out.empty() && x.start <= out.back().end + gap) {
      out.back().end = std::max(out.back().end, x.end);
    } else {
      out.push_back(x);
    }
  }
  return out;
}

// Poses of one input over `ranges`: joints that never move there are sent once, the others as
// quantised quaternions (x, y, z at 1/32767 with w >= 0 implied), the root position as float32.
Json PoseTrack(const Clip& clip, const std::vector<Range>& ranges) {
  const auto joints = static_cast<std::size_t>(clip.skeleton.joint_count());
  const double step = std::max(1.0, clip.fps / kReportPoseFps);
  std::vector<bool> moving(joints, false);
  const std::span<const Eigen::Quaternionf> first = clip.Pose(ranges.empty() ? 0 : ranges.front().start);
  for (const Range& r : ranges) {
    for (std::size_t f = r.start; f < r.end; ++f) {
      const auto pose = clip.Pose(f);
      for (std::size_t k = 0; k < joints; ++k) {
        if (!moving[k] && !pose[k].coeffs().isApprox(first[k].coeffs(), 1e-6f)) moving[k] = true;
      }
    }
  }
  Json track;
  track["moving"] = Json::array();
  track["fixed"] = Json::array();
  for (std::size_t k = 0; k < joints; ++k) {
    if (moving[k]) {
      track["moving"].push_back(k);
    } else {
      const Eigen::Quaternionf q = first[k].normalized();
      track["fixed"].push_back({k, q.w(), q.x(), q.y(), q.z()});
    }
  }
  track["segments"] = Json::array();
  for (const Range& r : ranges) {
    const auto samples = static_cast<std::size_t>(std::floor(static_cast<double>(r.end - 1 - r.start) / step)) + 1;
    std::vector<std::uint8_t> root, rot;
    for (std::size_t i = 0; i < samples; ++i) {
      const auto f = std::min(r.end - 1, r.start + static_cast<std::size_t>(std::lround(static_cast<double>(i) * step)));
      const Eigen::Vector3f& p = clip.root_positions[f];
      for (int c = 0; c < 3; ++c) PutF32(&root, p[c]);
      const auto pose = clip.Pose(f);
      for (std::size_t k = 0; k < joints; ++k) {
        if (!moving[k]) continue;
        Eigen::Quaternionf q = pose[k].normalized();
        if (q.w() < 0) q.coeffs() = -q.coeffs();
        PutI16(&rot, q.x());
        PutI16(&rot, q.y());
        PutI16(&rot, q.z());
      }
    }
    track["segments"].push_back({{"start", r.start}, {"step", step}, {"n", samples},
                                 {"root", Base64(root)}, {"rot", Base64(rot)}});
  }
  return track;
}

Json SkeletonJson(const Skeleton& s) {
  Json j;
  j["names"] = s.names;
  j["parents"] = s.parents;
  Json offsets = Json::array();
  for (const auto& o : s.offsets) offsets.push_back({o.x(), o.y(), o.z()});
  j["offsets"] = offsets;
  Json ends = Json::array();
  for (std::size_t e = 0; e < s.end_site_parents.size(); ++e) {
    const auto& o = s.end_site_offsets[e];
    ends.push_back({s.end_site_parents[e], o.x(), o.y(), o.z()});
  }
  j["end_sites"] = ends;
  return j;
}

Json SpanJson(const SourceSpan& s) { return {s.input, s.start, s.end}; }

// Fills every `@KEY@` of the template in one pass, so a value can never be mistaken for a
// placeholder (a file named "@MOTIF_DATA@" stays a name).
std::string FillTemplate(std::string_view tmpl, const std::vector<std::pair<std::string_view, std::string_view>>& values) {
  std::string out;
  std::size_t at = 0;
  while (true) {
    std::size_t next = std::string_view::npos, which = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::size_t p = tmpl.find(values[i].first, at);
      if (p < next) {
        next = p;
        which = i;
      }
    }
    if (next == std::string_view::npos) break;
    out.append(tmpl.substr(at, next - at));
    out.append(values[which].second);
    at = next + values[which].first.size();
  }
  out.append(tmpl.substr(at));
  return out;
}

std::string EscapeHtml(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

Result<std::string> BuildReportHtml(const Json& doc, std::span<const Clip> clips,
                                    std::span<const std::string> paths) {
  MOTIF_CHECK(clips.size() == paths.size(), "one path per clip");
  auto groups = ReadDocGroups(doc, clips);
  if (!groups.ok()) return groups.error();

  std::vector<std::vector<Range>> wanted(clips.size());
  Json page_groups = Json::array();
  for (const DocGroup& g : *groups) {
    Json occ = Json::array();
    for (const SourceSpan& s : g.occurrences) {
      occ.push_back(SpanJson(s));
      wanted[static_cast<std::size_t>(s.input)].push_back({s.start, s.end});
    }
    wanted[static_cast<std::size_t>(g.exemplar.input)].push_back({g.exemplar.start, g.exemplar.end});
    page_groups.push_back({{"occ", occ}, {"exemplar", SpanJson(g.exemplar)}, {"exemplar_index", g.exemplar_index}});
  }

  std::vector<const Skeleton*> skeletons;
  Json page_inputs = Json::array();
  for (std::size_t i = 0; i < clips.size(); ++i) {
    const Clip& c = clips[i];
    std::size_t si = 0;
    while (si < skeletons.size() && !(*skeletons[si] == c.skeleton)) ++si;
    if (si == skeletons.size()) skeletons.push_back(&c.skeleton);
    // Ranges less than a second apart are sent as one: fewer segments, little extra.
    const auto gap = static_cast<std::size_t>(c.fps);
    Json in = {{"name", std::filesystem::path(paths[i]).filename().string()},
               {"path", paths[i]},
               {"fps", c.fps},
               {"frames", c.frame_count()},
               {"skeleton", si}};
    in["track"] = PoseTrack(c, MergedRanges(std::move(wanted[i]), gap));
    page_inputs.push_back(std::move(in));
  }
  Json page_skeletons = Json::array();
  for (const Skeleton* s : skeletons) page_skeletons.push_back(SkeletonJson(*s));

  Json data = {{"format", "motifstream.report/1"},
               {"mine", doc},
               {"inputs", page_inputs},
               {"skeletons", page_skeletons},
               {"groups", page_groups}};
  // "</" would end the <script> element early; "<\/" is the same JSON string.
  std::string json = DumpJson(std::move(data));
  for (std::size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 3)) {
    json.insert(at + 1, "\\");
  }

  std::string title = "motif report";
  if (paths.size() == 1) {
    title += ": " + std::filesystem::path(paths[0]).filename().string();
  } else if (!paths.empty()) {
    title += ": " + std::to_string(paths.size()) + " inputs";
  }
  const std::string escaped_title = EscapeHtml(title);
  return FillTemplate(ReportPageHtml(), {{"@MOTIF_TITLE@", escaped_title},
                                         {"@MOTIF_SCRIPT@", ReportPageJs()},
                                         {"@MOTIF_DATA@", json}});
}

CLI::App* AddReportCommand(CLI::App& app, MineOptions* opts) {
  CLI::App* cmd = app.add_subcommand("report", "Mine files and write a self-contained HTML report");
  AddInputOptions(cmd, &opts->input);
  AddDetectorOptions(cmd, &opts->detector);
  cmd->add_option("-o,--output", opts->html, "The HTML file to write")->required();
  opts->html_flag = "-o";
  cmd->add_option("--json", opts->json, "Also write the result as JSON to PATH ('-' = stdout)");
  cmd->add_option("--export", opts->export_dir, "Also write every motif as BVH clips into DIR");
  return cmd;
}

}  // namespace motif::cli
