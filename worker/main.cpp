// rheosweep-worker: one binary, one short block per subcommand; each block
// only parses its options and calls a function from its own library.
// docs/cli.md is generated from these definitions (`--help-markdown`).
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/cli_support.h"
#include "common/endpoint.h"

#include "worker/process/worker_process.h"
#include "worker/run/analyze_command.h"
#include "worker/run/run_command.h"
#include "worker/run/series_command.h"

int main(int argc, char** argv) {
  CLI::App app{"shears a packing of frictional soft disks to steady state"};
  app.require_subcommand(0, 1);

  // run: one job without a scheduler (worker/run/run_command.h).
  rheo::RunCommandOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "Run one job; result JSON on stdout or --out");
  run_cmd->add_option("job", run.job_path, "job file (JSON, docs/job.md)")->required();
  run_cmd->add_option("--out", run.out_path, "write the result JSON here (atomically)");
  run_cmd->add_option("--set", run.sets, "override a job field, dotted key: --set run.strain_max=3");
  run_cmd->add_option("--format", run.format, "json (default) or table")->check(CLI::IsMember({"json", "table"}));
  run_cmd->add_option("--checkpoint", run.checkpoint_path, "write checkpoints to this file");
  run_cmd
      ->add_option("--checkpoint-interval", run.checkpoint_interval_s,
                   "at most this many seconds between checkpoints (shorter early in a job: docs/result.md)")
      ->capture_default_str();
  // The old name, kept so that scripts keep working; hidden from --help.
  run_cmd
      ->add_option_function<double>(
          "--checkpoint-every",
          [&run](double s) {
            std::cerr << "rheosweep-worker run: --checkpoint-every is deprecated; use --checkpoint-interval\n";
            run.checkpoint_interval_s = s;
          },
          "deprecated name of --checkpoint-interval")
      ->group("");
  run_cmd->add_option("--resume", run.resume_path, "continue from this checkpoint");
  run_cmd->add_option("--threads", run.threads, "engine threads for the job, 1 .. 1024 (same bits for every count)")
      ->check(CLI::Range(1, 1024));
  run_cmd
      ->add_option("--progress", run.progress_interval_s,
                   "a progress line on stderr every this many seconds (0.1 .. 1e9; 0: never), with when the error "
                   "is predicted to reach its target and when the job's budget ends, at the speed so far; on a "
                   "terminal the line is rewritten in place (default: every 5 s on a terminal, none when stderr "
                   "is redirected)")
      ->type_name("SECONDS");
  run_cmd->add_option("--snapshot", run.snapshot_prefix,
                      "prefix of the snapshot files of a job asking for \"snapshot\" (default: beside --out)");

  // validate: check a job file (exit 0, or 2 with the reason).
  std::string validate_path;
  std::vector<std::string> validate_sets;
  CLI::App* validate_cmd = app.add_subcommand("validate", "Check a job file; exit 0, or 2 with the reason");
  validate_cmd->add_option("job", validate_path, "job file (JSON)")->required();
  validate_cmd->add_option("--set", validate_sets, "override a job field before validating");

  // --connect: a worker that dials a scheduler (worker/process/worker_process.h).
  rheo::WorkerOptions connect;
  double idle_exit = -1;
  app.add_option("--connect", connect.endpoint, "scheduler endpoint: tcp://HOST:PORT or ipc://PATH");
  app.add_option("--checkpoint-interval", connect.checkpoint_interval_s,
                 "at most this many seconds between checkpoints (shorter early in a job: docs/result.md)")
      ->capture_default_str();
  app.add_option("--idle-exit", idle_exit, "exit after this many seconds with no job (default: never)");
  app.add_option("--server-key", connect.server_key_file, "CURVE: the scheduler's public key file (PREFIX.pub)");
  app.add_option("--key", connect.key_file, "CURVE: this worker's secret key file (PREFIX.key)");
  app.add_option("--worker-id", connect.worker_id, "name in the scheduler's log (default host-pid-random)");
  app.add_option("--spool", connect.spool_dir, "keep undelivered results in this directory");
  app.add_option("--snapshot-dir", connect.snapshot_dir,
                 "write the snapshot of a job asking for \"snapshot\" to DIR/JOB_ID.snapshot.*");
  double silence_exit = -1;
  app.add_option("--exit-on-silence", silence_exit,
                 "exit (code 1) when the scheduler has said nothing for this many seconds (default: never)");
  app.add_option("--parent-pid", connect.parent_pid,
                 "exit when this process dies (rheosweep run passes its own pid)");
  app.add_option("--threads", connect.threads,
                 "engine threads per job, 1 .. 1024, reported to the scheduler as this worker's cores (default 1)");

  // analyze: microstructure groups on one XYZ file (worker/run/analyze_command.h).
  rheo::AnalyzeOptions analyze;
  CLI::App* analyze_cmd = app.add_subcommand("analyze", "Analyse one configuration file (extended XYZ); JSON on stdout");
  analyze_cmd->add_option("file", analyze.path, "configuration (extended XYZ, docs/analysis.md)")->required();
  analyze_cmd->add_option("--observables", analyze.observables, "groups: correlations,connectivity,loops,snapshot")
      ->delimiter(',');
  analyze_cmd->add_option("--snapshot-prefix", analyze.snapshot_prefix, "snapshot files PREFIX.{xyz,png,svg}");

  // series: the sampled scalar series of a checkpoint as CSV (worker/run/series_command.h).
  rheo::SeriesOptions series;
  CLI::App* series_cmd =
      app.add_subcommand("series", "Write the sampled scalar series of a job's checkpoint as CSV (stdout or --out)");
  series_cmd->add_option("job", series.job_path, "the job file the checkpoint belongs to (JSON)")->required();
  series_cmd->add_option("checkpoint", series.checkpoint_path, "checkpoint file (run --checkpoint)")->required();
  series_cmd->add_option("--set", series.sets, "the same overrides as the run");
  series_cmd->add_option("--columns", series.columns, "columns, in this order (default all: docs/result.md)")
      ->delimiter(',');
  series_cmd->add_option("--out", series.out_path, "write the CSV here (atomically)");

  if (argc == 2 && std::string(argv[1]) == "--help-markdown") {
    std::cout << rheo::cli_markdown(app, "rheosweep-worker");
    return 0;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Usage errors are bad input too: one line, exit 2 (--help exits 0).
    return rheo::report_parse_error(app, e, "rheosweep-worker", argc, argv);
  }
  if (*run_cmd) return rheo::run_command(run);
  if (*validate_cmd) return rheo::validate_command(validate_path, validate_sets);
  if (*analyze_cmd) return rheo::analyze_command(analyze, std::cout, std::cerr);
  if (*series_cmd) return rheo::series_command(series, std::cout, std::cerr);
  if (!connect.endpoint.empty()) {
    if (idle_exit >= 0) connect.idle_exit_s = idle_exit;
    if (silence_exit >= 0) connect.silence_exit_s = silence_exit;
    try {
      connect.endpoint = rheo::checked_endpoint("--connect", connect.endpoint, rheo::EndpointUse::connect);
    } catch (const rheo::EndpointError& e) {
      std::cerr << "rheosweep-worker: " << e.what() << "\n";
      return 2;
    }
    return rheo::connect_command(connect);
  }
  std::cerr << "rheosweep-worker: give a subcommand (run, validate, analyze, series) or --connect ENDPOINT (see --help)\n";
  return 2;
}
