// SPDX-License-Identifier: MIT
// `motif info`: what each motion file holds and which joints the features use.
#include "info.h"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "motif/motion/features.h"

namespace motif::cli {

CLI::App* AddInfoCommand(CLI::App& app, InfoOptions* opts) {
  CLI::App* cmd = app.add_subcommand("info", "Describe motion files: format, joints, frames, fps");
  AddInputOptions(cmd, &opts->input);
  cmd->add_flag("--json", opts->json, "One JSON object per file (JSON lines)");
  return cmd;
}

int RunInfo(const InfoOptions& opts) {
  auto inputs = LoadInputs(opts.input);
  if (!inputs.ok()) return ReportError(inputs.error());
  for (const auto& in : *inputs) {
    const Clip& c = in.clip;
    const std::vector<float> w = ResolveJointWeights(c.skeleton, {});
    const std::string rig = PresetWeights(c.skeleton).rig;
    std::vector<std::string> weighted;
    for (std::size_t j = 0; j < w.size(); ++j) {
      if (w[j] > 0) weighted.push_back(c.skeleton.names[j]);
    }
    if (opts.json) {
      nlohmann::ordered_json j;
      j["path"] = in.path;
      j["format"] = c.format;
      j["joints"] = c.skeleton.joint_count();
      j["end_sites"] = c.skeleton.end_site_parents.size();
      j["channels"] = c.channel_count;
      j["frames"] = c.frame_count();
      j["fps"] = c.fps;
      j["duration_s"] = c.duration_seconds();
      j["first_frame"] = c.first_frame_number;
      j["rig"] = rig;
      j["weighted_joints"] = weighted;
      std::printf("%s\n", DumpJson(std::move(j)).c_str());
    } else {
      std::string names;
      for (const auto& n : weighted) names += (names.empty() ? "" : " ") + n;
      std::printf("%s\n  format   %s\n  joints   %d (%zu end sites)\n  %-8s %d\n  frames   %zu\n"
                  "  fps      %g\n  duration %.2f s\n  rig      %s\n  weighted %zu: %s\n",
                  in.path.c_str(), c.format.c_str(), c.skeleton.joint_count(),
                  c.skeleton.end_site_parents.size(), c.format == "bvh" ? "channels" : "dof",
                  c.channel_count, c.frame_count(), c.fps, c.duration_seconds(), rig.c_str(),
                  weighted.size(), names.c_str());
    }
  }
  return kExitOk;
}

}  // namespace motif::cli
