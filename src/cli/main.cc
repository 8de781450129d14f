// rangebrep <command> [options]: a thin layer over the library. Exit status:
// 0 done, 1 ran but failed, 2 bad input or usage (DESIGN.md).
#include <exception>
#include <iostream>

#include "cli/commands.h"
#include "rangebrep/errors.h"

int main(int argc, char** argv) {
  CLI::App app{
      "rangebrep: exact boundary representations of polyhedral objects from "
      "range images"};
  app.require_subcommand(1);
  rangebrep::cli::RegisterInfo(app);
  rangebrep::cli::RegisterSynth(app);
  rangebrep::cli::RegisterEval(app);
  rangebrep::cli::RegisterSegment(app);
  rangebrep::cli::RegisterSegcomp(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const rangebrep::InputError& e) {
    std::cerr << "rangebrep: error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "rangebrep: error: " << e.what() << "\n";
    return 2;
  } catch (const rangebrep::Failure& e) {
    std::cerr << "rangebrep: failed: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "rangebrep: failed: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "rangebrep: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
