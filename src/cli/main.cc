// rangebrep <command> [options]: a thin layer over the library. Exit status:
// 0 done, 1 ran but failed, 2 bad input or usage (DESIGN.md).
#include <exception>
#include <iostream>

#include "cli/commands.h"
#include "rangebrep/errors.h"

#if defined(__GLIBC__)
#include <malloc.h>    // mallopt
#include <sys/mman.h>  // madvise
#include <unistd.h>    // sbrk

#include <cstdint>
#include <cstdlib>
#endif

namespace {

// Keep freed image-sized buffers in the heap instead of handing them back
// to the kernel: every stage returns fresh maps of a few MB, and with
// glibc's defaults each is mmap'd and unmapped per call, so every image
// paid ~1,700 page faults (two thirds of the normals' time). The library
// API returns results by value, so reuse has to happen in the allocator.
// And a first touch still faults a page at a time: on a virtual machine
// that is ~10 us per 4 kB, over half of a 512x512 image's segmentation
// (100 ms against 37 ms on the ABW images). So the heap is reserved in
// one stretch (address space only) and that stretch asked for transparent
// huge pages, one fault per 2 MB (as glibc.malloc.hugetlb=1 would do).
void TuneAllocator() {
#if defined(__GLIBC__)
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
  rangebrep::cli::RegisterInfo(app);
  rangebrep::cli::RegisterSynth(app);
  rangebrep::cli::RegisterEval(app);
  rangebrep::cli::RegisterReconstruct(app);
  rangebrep::cli::RegisterFuse(app);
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
