include(GoogleTest)

# Real meshes come from Debian's libcgal-demo package; the fixture below unpacks
# them into the build folder once (never committed).
set(CAGEDEFORM_TEST_DATA ${CMAKE_BINARY_DIR}/test-data)
add_test(NAME fetch_test_meshes
  COMMAND ${CMAKE_COMMAND} -DDEST=${CAGEDEFORM_TEST_DATA}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/fetch_test_meshes.cmake)
set_tests_properties(fetch_test_meshes PROPERTIES FIXTURES_SETUP test_meshes)

file(GLOB CORE_TEST_SOURCES CONFIGURE_DEPENDS core/*.cpp)
add_executable(core_tests ${CORE_TEST_SOURCES})
target_include_directories(core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# OpenMesh: the independent reader our OFF/PLY/STL readers are compared with.
target_link_libraries(core_tests PRIVATE cagedeform_core OpenMeshCore GTest::gtest GTest::gtest_main)
if(CAGEDEFORM_HAVE_LEVELSET)
  target_link_libraries(core_tests PRIVATE cagedeform_levelset)
endif()
target_compile_definitions(core_tests PRIVATE
  CAGEDEFORM_TEST_DATA="${CAGEDEFORM_TEST_DATA}"
  CAGEDEFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(core_tests
  PROPERTIES FIXTURES_REQUIRED test_meshes TIMEOUT 600
  DISCOVERY_TIMEOUT 60)

# Command-line tests: the real binary, bad input, exit codes, output files.
file(GLOB CLI_TEST_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
if(CLI_TEST_SOURCES)
  add_executable(cli_tests ${CLI_TEST_SOURCES})
  target_include_directories(cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(cli_tests PRIVATE cagedeform_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(cli_tests PRIVATE
    CAGEDEFORM_TEST_DATA="${CAGEDEFORM_TEST_DATA}"
    CAGEDEFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    CAGEDEFORM_BIN="$<TARGET_FILE:cagedeform>")
  add_dependencies(cli_tests cagedeform)
  if(CAGEDEFORM_HAVE_LEVELSET)
    target_compile_definitions(cli_tests PRIVATE CAGEDEFORM_HAVE_LEVELSET=1)
  endif()
  if(CAGEDEFORM_SANITIZE)
    target_compile_definitions(cli_tests PRIVATE CAGEDEFORM_SANITIZED=1)
  endif()
  gtest_discover_tests(cli_tests
    PROPERTIES FIXTURES_REQUIRED test_meshes TIMEOUT 600
    DISCOVERY_TIMEOUT 60)
endif()

if(CAGEDEFORM_HAVE_EDITOR AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/editor/CMakeLists.txt)
  add_subdirectory(editor)
endif()

add_subdirectory(install)
