# The fuzz targets (docs/reliability.md): one libFuzzer program per border of ismc, under AddressSanitizer and
# UndefinedBehaviorSanitizer. Configured only with ISMC_FUZZ=ON (the top-level CMakeLists.txt, a tree of its
# own: make test-fuzz), which builds nothing else: the targets compile the few library sources they reach, not
# the whole ismc_host.
#
# Each target is run by CTest twice: a smoke run of a fixed number of executions from its seed corpus
# (corpus/<target>, read only: new inputs go to a scratch folder of the build tree) with its dictionary, and a
# run over every input that ever crashed or hung it (regressions/<target>). scripts/fuzz runs them for as long
# as asked.

set(ISMC_FUZZ_COMPILE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -O1 -g1)
set(ISMC_FUZZ_LINK -fsanitize=fuzzer,address,undefined)

# The library sources the readers reach, instrumented (coverage and sanitizers).
set(src ${PROJECT_SOURCE_DIR}/src)
add_library(ismc_fuzz_io STATIC
  ${src}/io/yaml_util.cpp ${src}/io/model_file.cpp ${src}/io/urdf_model.cpp ${src}/io/scenario.cpp
  ${src}/io/scenario_reference.cpp ${src}/io/sweep_spec.cpp ${src}/io/number_list.cpp ${src}/run/scenario.cpp
  ${src}/analysis/dlcc_options.cpp
  ${src}/model/builtin.cpp ${src}/model/builtin_iust6r.cpp ${src}/model/builtin_puma560.cpp
  ${src}/model/builtin_two_link.cpp)
target_link_libraries(ismc_fuzz_io PUBLIC ismc_core yaml-cpp nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE ${urdfdom_LIBRARIES} PkgConfig::TINYXML)
target_include_directories(ismc_fuzz_io PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_options(ismc_fuzz_io PRIVATE ${ISMC_FUZZ_COMPILE} ${ISMC_WARNINGS})

# name, max_len (bytes), runs of the smoke test
set(ISMC_FUZZ_TARGETS
  "model 8192 6000"
  "urdf 16384 3000"
  "scenario 8192 1500"
  "sweep_spec 4096 8000"
  "number_list 256 20000"
  "frame 2048 20000"
  "firmware 4096 4000")

set(ISMC_FUZZ_ENV ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1)
foreach(entry ${ISMC_FUZZ_TARGETS})
  separate_arguments(entry)
  list(GET entry 0 name)
  list(GET entry 1 max_len)
  list(GET entry 2 runs)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ismc_fuzz_io)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE ISMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(fuzz_${name} PRIVATE ${ISMC_FUZZ_COMPILE} ${ISMC_WARNINGS})
  target_link_options(fuzz_${name} PRIVATE ${ISMC_FUZZ_LINK})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(dict ${CMAKE_CURRENT_SOURCE_DIR}/dict/${name}.dict)
  set(dict_arg)
  if(EXISTS ${dict})
    set(dict_arg -dict=${dict})
  endif()
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/smoke/${name})
  # The smoke run: new inputs go to the scratch folder (emptied first), the seed corpus is only read.
  add_test(NAME Fuzz.${name}.Smoke
           COMMAND sh -c "rm -rf '${scratch}' && mkdir -p '${scratch}' && exec \"$0\" \"$@\""
                   $<TARGET_FILE:fuzz_${name}> -runs=${runs} -max_len=${max_len} -timeout=10 -rss_limit_mb=2048
                   -seed=1 -print_final_stats=1 ${dict_arg} -artifact_prefix=${scratch}/ ${scratch} ${corpus})
  # Every input that ever crashed or hung this target, each run once (files given one by one: libFuzzer runs
  # them and exits).
  add_test(NAME Fuzz.${name}.Regressions
           COMMAND sh -c "set -- '${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}'/*; \
[ -e \"$1\" ] || { echo 'no regression inputs'; exit 0; }; \
exec '$<TARGET_FILE:fuzz_${name}>' -timeout=10 -rss_limit_mb=2048 \"$@\"")
  set_tests_properties(Fuzz.${name}.Smoke Fuzz.${name}.Regressions PROPERTIES ENVIRONMENT "${ISMC_FUZZ_ENV}"
                       TIMEOUT 600)
endforeach()
