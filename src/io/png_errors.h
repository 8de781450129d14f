// libpng's errors for our messages: its error handler keeps the message and
// jumps back to the setjmp of the caller; its warnings are dropped (the one
// message a user sees is ours). Shared by the PNG reader and writer.
#ifndef RANGEBREP_IO_PNG_ERRORS_H_
#define RANGEBREP_IO_PNG_ERRORS_H_

#include <png.h>

#include <csetjmp>
#include <string>

namespace rangebrep::io_internal {

struct PngErrorState {
  std::jmp_buf jump;
  std::string message;
};

// The error pointer of the png struct must be a PngErrorState.
[[noreturn]] inline void OnPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  state->message = message;
  std::longjmp(state->jump, 1);
}

inline void OnPngWarning(png_structp, png_const_charp) {}

}  // namespace rangebrep::io_internal

#endif  // RANGEBREP_IO_PNG_ERRORS_H_
