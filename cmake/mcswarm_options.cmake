# Compiler settings shared by every mcswarm target, carried by the interface target mcswarm_options.
add_library(mcswarm_options INTERFACE)
target_compile_options(mcswarm_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual -Wcast-align
  -Wimplicit-fallthrough -Wmissing-declarations
  # Bit-identical results across builds: never fuse a*b+c into an FMA behind our back.
  -ffp-contract=off
  # Nothing reads errno after a maths call; without it a square root is one instruction instead of
  # one plus a library call for negative arguments, and loops with square roots can be vectorised.
  # It changes no value (unlike -ffast-math, which stays off).
  -fno-math-errno)
if(MCSWARM_WERROR)
  target_compile_options(mcswarm_options INTERFACE -Werror)
endif()
if(MCSWARM_SANITIZE)
  target_compile_options(mcswarm_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                   -fno-sanitize-recover=all)
  target_link_options(mcswarm_options INTERFACE -fsanitize=address,undefined)
endif()
if(MCSWARM_BUILD_FUZZERS)
  # Coverage for libFuzzer in everything; the harnesses link with -fsanitize=fuzzer (fuzz/).
  target_compile_options(mcswarm_options INTERFACE -fsanitize=fuzzer-no-link)
  target_link_options(mcswarm_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
# The program version, recorded with every stored result.
target_compile_definitions(mcswarm_options INTERFACE MCSWARM_VERSION="${PROJECT_VERSION}")
