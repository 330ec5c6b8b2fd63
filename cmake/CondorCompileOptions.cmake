# Flags every condor target links, as INTERFACE targets (pbrt-v4's pbrt_warnings / pbrt_opt).
# No -Wnull-dereference: GCC 12 at -O3 reports false positives inside libstdc++ streams.

add_library(condor_warnings INTERFACE)
add_library(condor::warnings ALIAS condor_warnings)
target_compile_options(condor_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(CONDOR_WERROR)
  target_compile_options(condor_warnings INTERFACE -Werror)
endif()

add_library(condor_opt INTERFACE)
add_library(condor::opt ALIAS condor_opt)
# Release: -O3, portable x86-64 unless CONDOR_NATIVE. No -ffast-math: the energy must be exact
# to 1e-12 relative and bit-reproducible across thread counts.
target_compile_options(condor_opt INTERFACE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)
# No multiply-add contraction (GCC contracts by default in C++, Clang within an expression): the
# kernel's AVX-512, AVX2 and baseline objects (core/sweep_kernel.h) and a -march=native build
# must round every operation identically. No errno from sqrt, so the lane loops vectorise; condor never reads
# errno.
target_compile_options(condor_opt INTERFACE -ffp-contract=off -fno-math-errno)
if(CONDOR_NATIVE)
  # Not for the sweep kernel's objects, which set their own -march (core/CMakeLists.txt):
  # -march=native after it would turn the AVX2 and baseline kernels into native ones too.
  target_compile_options(condor_opt INTERFACE
    $<$<NOT:$<BOOL:$<TARGET_PROPERTY:CONDOR_KERNEL_ISA>>>:-march=native>)
endif()
if(CONDOR_SANITIZE)
  target_compile_options(condor_opt INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                              -fno-sanitize-recover=undefined)
  target_link_options(condor_opt INTERFACE -fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    target_compile_options(condor_opt INTERFACE
      -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/cmake/sanitizer-ignorelist.txt)
  endif()
endif()
