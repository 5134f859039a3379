// roverhm: command-line entry. Each subcommand is a study in studies/; `roverhm --help` and
// `roverhm SUBCOMMAND --help` document every option. The exit code says whether the work was
// done (studies/io/exit_codes.h): 0 done, 1 bad usage or input, 2 the work ran but failed,
// 3 refused to write (existing output without --force, or locked by another roverhm process),
// 4 internal error (a programmer error: please report it).
#include <cstdio>
#include <exception>
#include <new>

#include <CLI/CLI.hpp>

#include "studies/accuracy_command.h"
#include "studies/bench/bench_command.h"
#include "studies/calibrate/calibrate_command.h"
#include "studies/calibrate/detectors_command.h"
#include "studies/calibrate/identify_command.h"
#include "studies/calibrate/tune_command.h"
#include "studies/detectability/detectability_command.h"
#include "studies/io/exit_codes.h"
#include "studies/monitor/monitor_command.h"
#include "studies/montecarlo/montecarlo_command.h"
#include "studies/reproduce/reproduce_command.h"
#include "studies/run/run_command.h"

int main(int argc, char** argv) {
  CLI::App app{"roverhm: rover health monitoring and fault detection toolkit"};
  app.footer(
      "Exit codes: 0 the work was done; 1 bad usage or input (flag, config, study, log, terrain, "
      "unwritable output path); 2 the work ran but failed (solver failure, mission not started, "
      "every run of a study failed, parameters not identifiable, an output not written fully, out "
      "of memory; outputs already written are kept); 3 refused to write (output exists without "
      "--force, or another roverhm process is writing it); 4 internal error (a bug: please "
      "report it).");
  app.require_subcommand(1);
  roverhm::AddSimulateCommand(app);
  roverhm::AddRunCommand(app);
  roverhm::AddMonitorCommand(app);
  roverhm::AddReproduceCommand(app);
  roverhm::AddMonteCarloCommand(app);
  roverhm::AddDetectabilityCommand(app);
  roverhm::AddCalibrateCommand(app);
  roverhm::AddTuneCommand(app);
  roverhm::AddDetectorsCommand(app);
  roverhm::AddIdentifyCommand(app);
  roverhm::AddAccuracyCommand(app);
  roverhm::AddBenchCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help (and --version) are successes; every other CLI11 error is bad usage, whatever
    // CLI11's own numbering.
    const int cli_code = app.exit(e);
    return cli_code == static_cast<int>(CLI::ExitCodes::Success) ? roverhm::kExitDone
                                                                 : roverhm::kExitBadInput;
  } catch (const std::bad_alloc&) {
    // Every size the input drives is bounded before allocation: this is the machine's memory.
    std::fprintf(stderr, "roverhm: failed: out of memory\n");
    return roverhm::kExitWorkFailed;
  } catch (const std::exception& e) {
    const int code = roverhm::ExitCodeOf(e);
    std::fprintf(stderr, "roverhm: %s: %s%s\n", roverhm::ExitCodeWord(code), e.what(),
                 code == roverhm::kExitInternal ? " (this is a bug in roverhm: please report it)" : "");
    return code;
  } catch (...) {
    std::fprintf(stderr, "roverhm: internal error: an exception that is not a std::exception (this "
                         "is a bug in roverhm: please report it)\n");
    return roverhm::kExitInternal;
  }
  return roverhm::kExitDone;
}
