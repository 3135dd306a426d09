# libFuzzer targets (OMNIWBC_FUZZ=ON, clang: scripts/test_fuzz.sh builds them
# in build-fuzz/ and runs each for OMNIWBC_FUZZ_SECONDS as a ctest test
# fuzz.<target>; docs/reliability.md "Fuzzing").
set(OMNIWBC_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz.<target> test fuzzes")

add_custom_target(omniwbc_fuzzers)
set(OMNIWBC_SEED_ROOT ${CMAKE_CURRENT_BINARY_DIR}/seeds)

# omniwbc_fuzzer(name SOURCE file SEEDS glob...): the target, its seed corpus
# (the shipped files the globs match, copied at configure time, and the
# hand-made seeds of fuzz/seeds/<name>/) and its test.
function(omniwbc_fuzzer name)
  cmake_parse_arguments(F "" "SOURCE" "SEEDS" ${ARGN})
  add_executable(${name} ${F_SOURCE})
  target_link_libraries(${name} PRIVATE omniwbc_core omniwbc_io)
  target_compile_definitions(${name} PRIVATE OMNIWBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(omniwbc_fuzzers ${name})
  set(seed_dir ${OMNIWBC_SEED_ROOT}/${name})
  file(REMOVE_RECURSE ${seed_dir})
  file(MAKE_DIRECTORY ${seed_dir})
  set(files "")
  foreach(g IN LISTS F_SEEDS)
    file(GLOB_RECURSE matched ${PROJECT_SOURCE_DIR}/${g})
    list(APPEND files ${matched})
  endforeach()
  foreach(f IN LISTS files)
    # Flattened names: scenarios/thesis/base_only.yaml -> scenarios_thesis_base_only.yaml
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${f})
    string(REPLACE "/" "_" flat ${rel})
    configure_file(${f} ${seed_dir}/${flat} COPYONLY)
  endforeach()
  add_test(NAME fuzz.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}> ${OMNIWBC_FUZZ_SECONDS}
            ${CMAKE_CURRENT_BINARY_DIR}/runs/${name} ${seed_dir} ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
  math(EXPR timeout "${OMNIWBC_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT ${timeout})
endfunction()

omniwbc_fuzzer(fuzz_robot_yaml SOURCE fuzz_robot_yaml.cpp SEEDS robots/*.yaml)
omniwbc_fuzzer(fuzz_robot_urdf SOURCE fuzz_robot_urdf.cpp SEEDS tests/data/*.urdf)
omniwbc_fuzzer(fuzz_scenario SOURCE fuzz_scenario.cpp SEEDS scenarios/*.yaml tests/data/sweep_small.yaml)
omniwbc_fuzzer(fuzz_safety_curves SOURCE fuzz_safety_curves.cpp)
omniwbc_fuzzer(fuzz_safety_request SOURCE fuzz_safety_request.cpp SEEDS examples/safety/*.yaml)
omniwbc_fuzzer(fuzz_wheel_loads SOURCE fuzz_wheel_loads.cpp SEEDS examples/identification/*.yaml)
omniwbc_fuzzer(fuzz_motion_log SOURCE fuzz_motion_log.cpp)
omniwbc_fuzzer(fuzz_controller SOURCE fuzz_controller.cpp)
omniwbc_fuzzer(fuzz_safety_unit SOURCE fuzz_safety_unit.cpp)
