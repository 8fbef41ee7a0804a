# One place for the flags of our own targets (PCL's prebuilt libraries are not rebuilt).
#
# CBOSTM_ARCH picks the instruction set of our code. x86-64-v2 (SSE4.2 + POPCNT) makes the
# signature popcount a single instruction while keeping Eigen's 16-byte alignment, which is what
# Debian's SSE2-built libpcl expects; -march=native with AVX changes that alignment and breaks
# pcl::CropBox (see docs/building.md).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(CBOSTM_ARCH "x86-64-v2" CACHE STRING "Value of -march for cbostm's own code (empty = compiler default)")
else()
  set(CBOSTM_ARCH "" CACHE STRING "Value of -march for cbostm's own code (empty = compiler default)")
endif()

function(cbostm_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CBOSTM_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(CBOSTM_ARCH)
    target_compile_options(${target} PRIVATE -march=${CBOSTM_ARCH})
  endif()
endfunction()

# PCL's headers trigger warnings we cannot fix; include them as system headers.
function(cbostm_link_pcl target)
  target_include_directories(${target} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(${target} PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(${target} PRIVATE ${PCL_LIBRARIES})
endfunction()

# Sanitizers apply to every target of the tree (library, tools, tests), not only ours, so that a
# test's own buffers are checked too; a finding stops the process (no recovery) so that ctest
# reports it as a failure. tools/sanitize.sh runs the suite this way.
if(CBOSTM_SANITIZE)
  add_compile_options(-fsanitize=${CBOSTM_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CBOSTM_SANITIZE})
  # Under AddressSanitizer Eigen stops trusting glibc's 16-byte aligned malloc and pads its aligned
  # blocks itself, while Debian's libpcl (built without it) does not: a block PCL allocates and our
  # code frees (an ESF signature's vector) or the other way round is then freed wrong, which ASan
  # reports as a heap overflow in Eigen's handmade_aligned_free. Telling Eigen what glibc does
  # makes both sides agree again; an uninstrumented build has this value already.
  if(CBOSTM_SANITIZE MATCHES "address")
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()
