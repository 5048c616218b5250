# libFuzzer targets (STILLGRID_FUZZ=ON, clang++): every target feeds arbitrary bytes to one reader
# and accepts only sg::InputError; anything else (another exception, a crash, an ASan or UBSan
# report, a hang) is a bug. `make fuzz` runs each on its seed corpus in fuzz/corpus/<target>/.
function(sg_fuzz name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# The case-file reader is compiled here with toml++ in header-only mode, so that the TOML parser
# itself is instrumented (Debian ships it as an uninstrumented shared library) and the fuzzer's
# coverage feedback reaches into it. It only needs the solver's parameter structs.
sg_fuzz(fuzz_case_toml ${CMAKE_SOURCE_DIR}/src/io/config.cpp)
target_compile_definitions(fuzz_case_toml PRIVATE TOML_HEADER_ONLY=1)
target_link_libraries(fuzz_case_toml PRIVATE sg_solver)

sg_fuzz(fuzz_plot3d)
target_link_libraries(fuzz_plot3d PRIVATE sg_gridio)

sg_fuzz(fuzz_cgns)
target_link_libraries(fuzz_cgns PRIVATE sg_gridio)

sg_fuzz(fuzz_modal)
target_link_libraries(fuzz_modal PRIVATE sg_structure)

sg_fuzz(fuzz_nastran)
target_link_libraries(fuzz_nastran PRIVATE sg_structure)
