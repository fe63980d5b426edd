// SPDX-License-Identifier: MIT
// The `motif` command line: argument parsing and wiring only; exit 0 ok, 2 bad input.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "bench.h"
#include "common.h"
#include "export.h"
#include "info.h"
#include "listen.h"
#include "mine.h"
#include "replay.h"
#include "report.h"

int main(int argc, char** argv) {
  using namespace motif::cli;
  CLI::App app{"motif: find recurring movement patterns (motion motifs) in skeletal mocap"};
  app.set_version_flag("--version", "motif 0.1.0");
  app.require_subcommand(1);

  InfoOptions info;
  CLI::App* info_cmd = AddInfoCommand(app, &info);
  MineOptions mine;
  CLI::App* mine_cmd = AddMineCommand(app, &mine);
  MineOptions report;
  CLI::App* report_cmd = AddReportCommand(app, &report);
  MineOptions export_opts;
  CLI::App* export_cmd = AddExportCommand(app, &export_opts);
  BenchOptions bench;
  CLI::App* bench_cmd = AddBenchCommand(app, &bench);
  ListenOptions listen;
  CLI::App* listen_cmd = AddListenCommand(app, &listen);
  ReplayOptions replay;
  CLI::App* replay_cmd = AddReplayCommand(app, &replay);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "error: %s\n(run 'motif --help' for usage)\n", e.what());
    return kExitBadInput;
  }
  if (info_cmd->parsed()) return RunInfo(info);
  if (mine_cmd->parsed()) return RunMine(mine);
  if (report_cmd->parsed()) return RunMine(report);
  if (export_cmd->parsed()) return RunMine(export_opts);
  if (bench_cmd->parsed()) return RunBench(bench);
  if (listen_cmd->parsed()) return RunListen(listen);
  if (replay_cmd->parsed()) return RunReplay(replay);
  return kExitBadInput;
}
