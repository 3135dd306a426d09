// omniwbc: command-line tool of the omniwbc library (docs/cli.md).
#include <csignal>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "omniwbc/io/run_files.hpp"

int main(int argc, char** argv) {
  // A write past a file-size limit (ulimit -f, a batch system's quota) then fails
  // with EFBIG and is reported as the write error it is (exit 3, nothing left
  // that looks complete) instead of SIGXFSZ killing the tool mid-file.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"omniwbc: whole-body modelling, control and safety of omnidirectional mobile manipulators"};
  app.require_subcommand(1);
  omniwbc::cli::addKinCommand(app);
  omniwbc::cli::addDynCommand(app);
  omniwbc::cli::addExportCommand(app);
  omniwbc::cli::addIdentifyCommand(app);
  omniwbc::cli::addSimCommand(app);
  omniwbc::cli::addSweepCommand(app);
  omniwbc::cli::addDemoCommand(app);
  omniwbc::cli::addInfoCommand(app);
  omniwbc::cli::addSafetyCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // the command has printed why
  } catch (const CLI::ParseError& e) {
    std::cerr << "omniwbc: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const omniwbc::cli::UsageError& e) {
    std::cerr << "omniwbc: " << e.what() << "\n";
    return 2;
  } catch (const omniwbc::report::WriteError& e) {  // a full disk, an I/O error: the run's files are not written
    std::cerr << "omniwbc: cannot write the output: " << e.what() << "\n";
    return 3;
  } catch (const std::filesystem::filesystem_error& e) {  // the same, from a folder operation
    std::cerr << "omniwbc: cannot write the output: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "omniwbc: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
