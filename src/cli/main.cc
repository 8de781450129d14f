// rangebrep <command> [options]: a thin layer over the library. Exit status:
// 0 done, 1 ran but failed, 2 bad input or usage (DESIGN.md).
#include <exception>
#include <iostream>

#include "cli/commands.h"
#include "rangebrep/errors.h"

#if defined(__linux__)
#include <malloc.h>  // mallopt (glibc)
#endif

int main(int argc, char** argv) {
  // Keep freed image-sized buffers in the heap instead of handing them back
  // to the kernel: every stage returns fresh maps of a few MB, and with
  // glibc's defaults each is mmap'd and unmapped per call, so every image
  // paid ~1,700 page faults (two thirds of the normals' time). The library
  // API returns results by value, so reuse has to happen in the allocator.
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
  CLI::App app{
      "rangebrep: exact boundary representations of polyhedral objects from "
      "range images"};
  app.require_subcommand(1);
  rangebrep::cli::RegisterInfo(app);
  rangebrep::cli::RegisterSynth(app);
  rangebrep::cli::RegisterEval(app);
  rangebrep::cli::RegisterReconstruct(app);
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
