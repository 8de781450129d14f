// rangebrep <command> [options]: a thin layer over the library. Exit status:
// 0 done, 1 ran but failed, 2 bad input or usage (DESIGN.md).
#include <exception>
#include <iostream>

#include "cli/commands.h"
#include "rangebrep/errors.h"

#if defined(RANGEBREP_JEMALLOC)
// The allocator (linked by src/CMakeLists.txt): jemalloc, asked to back its
// memory with transparent huge pages, one page fault per 2 MB. A
// reconstruction touches ~140 bytes a pixel, mostly in image-sized maps
// each stage allocates afresh; with glibc's malloc every map over 32 MB is
// mmap'd, faulted 4 kB at a time and unmapped on free. On this project's
// virtual machines a fault costs ~10 us, so a 6000x4500 image spent two
// thirds of its 14 s in the kernel; with this, 4.7 s (README, "Large
// images"). jemalloc reads this symbol when it starts.
extern "C" {
const char* malloc_conf = "thp:always,metadata_thp:always";
}
#elif defined(__GLIBC__)
#include <malloc.h>    // mallopt
#include <sys/mman.h>  // madvise
#include <unistd.h>    // sbrk

#include <cstdint>
#include <cstdlib>
#define RANGEBREP_TUNE_GLIBC_MALLOC
#endif

namespace {

// Without jemalloc: keep freed image-sized buffers in glibc's heap instead
// of handing them back to the kernel (with the defaults each map of a few
// MB is mmap'd and unmapped per call, ~1,700 page faults an image), and
// reserve its first 256 MB in one stretch (address space only) asked for
// transparent huge pages, as glibc.malloc.hugetlb=1 would do. On a 512x512
// ABW image that took the segmentation from 100 ms to 37 ms; maps larger
// than 32 MB are still mmap'd.
void TuneAllocator() {
#if defined(RANGEBREP_TUNE_GLIBC_MALLOC)
  constexpr size_t kHeapStretch = size_t{256} << 20;
  constexpr uintptr_t kHugePage = uintptr_t{2} << 20;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, static_cast<int>(kHeapStretch));
  // More than the heap has yet: it grows, by the stretch.
  void* first = std::malloc(kHugePage);
  const uintptr_t begin =
      (reinterpret_cast<uintptr_t>(first) + kHugePage - 1) & ~(kHugePage - 1);
  const uintptr_t end = reinterpret_cast<uintptr_t>(sbrk(0));
  // Only advice: where the kernel has no huge pages it does nothing.
  if (first != nullptr && end > begin) {
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
  std::free(first);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  TuneAllocator();
  CLI::App app{
      "rangebrep: exact boundary representations of polyhedral objects from "
      "range images"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rangebrep " RANGEBREP_VERSION);
  app.footer(
      "Exit status: 0 done, 1 ran but failed, 2 bad input or usage. "
      "rangebrep COMMAND --help lists a command's options; man rangebrep "
      "has them all.");
  rangebrep::cli::RegisterInfo(app);
  rangebrep::cli::RegisterSynth(app);
  rangebrep::cli::RegisterEval(app);
  rangebrep::cli::RegisterReconstruct(app);
  rangebrep::cli::RegisterFuse(app);
  rangebrep::cli::RegisterBatch(app);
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
