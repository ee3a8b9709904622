# Tests: GoogleTest through CTest. Host unit tests, shader unit tests (test kernels that include
# the renderer's own GLSL, run on the Vulkan device), image tests and CLI tests.
include(GoogleTest)

set(DRT_TEST_SPIRV)
file(GLOB DRT_TEST_KERNELS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.comp)
foreach(kernel ${DRT_TEST_KERNELS})
  drt_compile_shader(DRT_TEST_SPIRV ${kernel})
endforeach()
add_custom_target(drt_test_shaders DEPENDS ${DRT_TEST_SPIRV})

file(GLOB DRT_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/host/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/images/*.cpp)
add_executable(drt_tests ${DRT_TEST_SOURCES})
add_dependencies(drt_tests drt_test_shaders drt)
target_compile_options(drt_tests PRIVATE ${DRT_WARNINGS})
target_include_directories(drt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(drt_tests PRIVATE
  DRT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  DRT_SCENES="${CMAKE_SOURCE_DIR}/scenes"
  DRT_BINARY="$<TARGET_FILE:drt>")
target_link_libraries(drt_tests PRIVATE drt_core GTest::gtest GTest::gtest_main)

# Validation layers on in every test that touches Vulkan: a message fails the test. Labels
# select parts of the suite (ctest -L): "host" needs no Vulkan device (the loader, the BVH;
# tests/host), "cli" runs build/drt as a user does (tests/images/test_cli.cpp), "device" is the
# rest (shader, image, stability, viewer tests). tools/test --sanitize runs host and cli.
set(DRT_HOST_TESTS "Gltf*:Bvh*:Specialize*:KernelCache*:ViewControls*:SobolEpochs*")
set(DRT_CLI_TESTS "Cli.*:*ValidSample.*:*InvalidSample.*")
gtest_discover_tests(drt_tests
  TEST_FILTER ${DRT_HOST_TESTS}
  TEST_LIST drt_host_tests
  PROPERTIES ENVIRONMENT "DRT_VALIDATION=1" LABELS host
  DISCOVERY_TIMEOUT 60)
gtest_discover_tests(drt_tests
  TEST_FILTER ${DRT_CLI_TESTS}
  TEST_LIST drt_cli_tests
  PROPERTIES ENVIRONMENT "DRT_VALIDATION=1" LABELS cli
  DISCOVERY_TIMEOUT 60)
gtest_discover_tests(drt_tests
  TEST_FILTER "*-${DRT_HOST_TESTS}:${DRT_CLI_TESTS}"
  TEST_LIST drt_device_tests
  PROPERTIES ENVIRONMENT "DRT_VALIDATION=1" LABELS device
  DISCOVERY_TIMEOUT 60)

# tools/farm on a real one-node Slurm cluster (tests/slurm/farm_on_slurm.sh: root and Debian's
# slurm packages, else skipped with the reason, shown as "Skipped" in CTest's summary). It
# runs alone: it times a kill, and it needs the cores.
add_test(NAME Slurm.FarmFourPiecesOnOneNode
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/farm_on_slurm.sh $<TARGET_FILE:drt> ${CMAKE_SOURCE_DIR})
set_tests_properties(Slurm.FarmFourPiecesOnOneNode PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 400 RUN_SERIAL TRUE LABELS slurm)
# tools/farm's job scripts without Slurm: --dry-run, the scripts run by hand, its refusals.
add_test(NAME Farm.DryRunScriptsRenderThePieces
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/farm_dry_run.sh $<TARGET_FILE:drt> ${CMAKE_SOURCE_DIR})
set_tests_properties(Farm.DryRunScriptsRenderThePieces PROPERTIES TIMEOUT 300 LABELS slurm)
