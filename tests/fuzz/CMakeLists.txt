# Fuzzing the readers of untrusted files (docs/fuzzing.md).
#
# Always: replay_corpus, a small driver that feeds every file of the seed and regression corpora
# through the readers, registered as the CTest test fuzz_corpus_replay (no clang needed).
# With -DCBOSTM_FUZZ=ON and clang: the libFuzzer targets fuzz_pcd and fuzz_ply, built with ASan,
# UBSan and coverage instrumentation over the reader sources (tools/fuzz.sh builds and runs them).
set(CBOSTM_FUZZ_TARGETS pcd ply)

add_executable(replay_corpus replay_corpus.cpp fuzz_input.cpp)
target_link_libraries(replay_corpus PRIVATE cbostm::cbostm)
cbostm_target_options(replay_corpus)
set(replay_dirs)
foreach(t ${CBOSTM_FUZZ_TARGETS})
  list(APPEND replay_dirs ${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
endforeach()
add_test(NAME fuzz_corpus_replay COMMAND replay_corpus ${replay_dirs})

if(CBOSTM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CBOSTM_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14")
  endif()
  set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  # The readers' sources, instrumented; the rest of the library is not needed to read a frame.
  file(GLOB reader_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/io/*.cpp)
  list(FILTER reader_sources EXCLUDE REGEX "pcd_write\\.cpp$")
  add_library(cbostm_readers_fuzz STATIC ${reader_sources})
  target_include_directories(cbostm_readers_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(cbostm_readers_fuzz PUBLIC cxx_std_20)
  target_compile_options(cbostm_readers_fuzz PUBLIC ${sanitize} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(cbostm_readers_fuzz PUBLIC -fsanitize=address,undefined)
  target_link_libraries(cbostm_readers_fuzz PUBLIC Eigen3::Eigen fmt::fmt)
  cbostm_target_options(cbostm_readers_fuzz)
  cbostm_link_pcl(cbostm_readers_fuzz)
  foreach(t ${CBOSTM_FUZZ_TARGETS})
    add_executable(fuzz_${t} fuzz_reader.cpp fuzz_input.cpp)
    target_compile_definitions(fuzz_${t} PRIVATE CBOSTM_FUZZ_FORMAT="${t}")
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${t} PRIVATE cbostm_readers_fuzz)
    cbostm_target_options(fuzz_${t})
  endforeach()
endif()
