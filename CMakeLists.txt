cmake_minimum_required(VERSION 3.20)
project(cagedeform VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# scripts/setup.sh builds on the machine that runs the binary, so tuning for
# the host CPU is safe and gives the SIMD kernels their full width. A package
# (cpack) is built with CAGEDEFORM_NATIVE=OFF for CAGEDEFORM_PORTABLE_ARCH; a
# binary started on a CPU without the instructions it was built for refuses
# with one sentence (src/app/cpu_check.cpp).
option(CAGEDEFORM_NATIVE "Compile for the host CPU (-march=native); OFF for a package" ON)
set(CAGEDEFORM_PORTABLE_ARCH "x86-64-v3" CACHE STRING
  "-march of a portable x86-64 build (CAGEDEFORM_NATIVE=OFF): x86-64, x86-64-v2, x86-64-v3 or x86-64-v4")
option(CAGEDEFORM_EDITOR "Build the interactive editor" ON)
set(CAGEDEFORM_X86_64 OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(CAGEDEFORM_X86_64 ON)
endif()
# scripts/test.sh --sanitize builds in build-sanitize/ with this on;
# scripts/fuzz.sh builds the libFuzzer targets (clang) in build-fuzz/.
option(CAGEDEFORM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CAGEDEFORM_FUZZ "Build the libFuzzer targets under fuzz/ (clang, sanitizers on)" OFF)

include(third_party/Dependencies.cmake)

add_compile_options(-Wall -Wextra)
# Nothing reads errno after math calls or unmasks floating-point traps: without
# errno sqrt/asin/log vectorise (libmvec); without traps GCC may evaluate a
# comparison both ways, which if-conversion of branch-free SIMD loops needs.
add_compile_options(-fno-math-errno -fno-trapping-math)
# GCC 12 reports false -Wmaybe-uninitialized positives inside its own AVX-512
# intrinsics when inlining Eigen's packet code (-march=native on AVX-512 hosts).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-maybe-uninitialized)
endif()
if(CAGEDEFORM_NATIVE)
  add_compile_options(-march=native)
  set(CAGEDEFORM_ARCH "-march=native")
elseif(CAGEDEFORM_X86_64)
  add_compile_options(-march=${CAGEDEFORM_PORTABLE_ARCH})
  set(CAGEDEFORM_ARCH "-march=${CAGEDEFORM_PORTABLE_ARCH}, portable")
else()
  set(CAGEDEFORM_ARCH "compiler default, portable")
endif()
if(CAGEDEFORM_SANITIZE OR CAGEDEFORM_FUZZ)
  # Every finding is fatal (no recovery), so a test or a fuzz run fails on it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CAGEDEFORM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
# The installed binary finds its resources at <bin>/<this>/{shaders,assets};
# from the build tree it falls back to the source checkout's folders.
file(RELATIVE_PATH CAGEDEFORM_DATA_FROM_BIN "/p/${CMAKE_INSTALL_BINDIR}" "/p/${CMAKE_INSTALL_DATADIR}/cagedeform")
set_source_files_properties(src/core/resources.cpp PROPERTIES COMPILE_DEFINITIONS
  "CAGEDEFORM_DATA_FROM_BIN=\"${CAGEDEFORM_DATA_FROM_BIN}\";CAGEDEFORM_SHADER_DIR=\"${CMAKE_SOURCE_DIR}/shaders\";CAGEDEFORM_ASSET_DIR=\"${CMAKE_SOURCE_DIR}/assets\"")
set_source_files_properties(src/core/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "CAGEDEFORM_ARCH=\"${CAGEDEFORM_ARCH}\"")

# ---------------------------------------------------------------- core
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/core/io/*.cpp src/core/methods/*.cpp)
add_library(cagedeform_core STATIC ${CORE_SOURCES})
target_include_directories(cagedeform_core PUBLIC src)
target_link_libraries(cagedeform_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX TBB::tbb
  PRIVATE OpenMeshCore OpenMeshTools PkgConfig::TINYOBJ nlohmann_json::nlohmann_json)
if(CHOLMOD_LIB AND CHOLMOD_INCLUDE)
  target_include_directories(cagedeform_core PUBLIC ${CHOLMOD_INCLUDE})
  target_link_libraries(cagedeform_core PUBLIC ${CHOLMOD_LIB})
  target_compile_definitions(cagedeform_core PUBLIC CAGEDEFORM_HAVE_CHOLMOD=1)
endif()

# ---------------------------------------------------------------- level sets
# Implicit surfaces advected by the vector-field tools (OpenVDB), a library
# of its own so that the core and the fuzz targets do not depend on OpenVDB.
set(CAGEDEFORM_HAVE_LEVELSET OFF)
if(OPENVDB_LIB AND OPENVDB_INCLUDE)
  file(GLOB LEVELSET_SOURCES CONFIGURE_DEPENDS src/core/levelset/*.cpp)
  add_library(cagedeform_levelset STATIC ${LEVELSET_SOURCES})
  target_include_directories(cagedeform_levelset SYSTEM PRIVATE ${OPENVDB_INCLUDE})
  target_link_libraries(cagedeform_levelset PUBLIC cagedeform_core PRIVATE ${OPENVDB_LIB} TBB::tbb)
  target_compile_definitions(cagedeform_levelset PUBLIC CAGEDEFORM_HAVE_LEVELSET=1)
  set(CAGEDEFORM_HAVE_LEVELSET ON)
else()
  message(STATUS "OpenVDB not found (libopenvdb-dev): vfield --implicit and the editor's level sets are left out")
endif()

# ---------------------------------------------------------------- editor
set(CAGEDEFORM_HAVE_EDITOR OFF)
if(CAGEDEFORM_EDITOR AND glfw3_FOUND AND OPENGL_FOUND AND IMGUI_FOUND)
  file(GLOB EDITOR_SOURCES CONFIGURE_DEPENDS src/editor/*.cpp)
  if(EDITOR_SOURCES)
    add_library(cagedeform_editor STATIC ${EDITOR_SOURCES})
    target_link_libraries(cagedeform_editor PUBLIC cagedeform_core glfw OpenGL::GL
      PkgConfig::IMGUI PkgConfig::STB nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
    if(CAGEDEFORM_HAVE_LEVELSET)
      target_link_libraries(cagedeform_editor PUBLIC cagedeform_levelset)
    endif()
    set(CAGEDEFORM_HAVE_EDITOR ON)
  endif()
endif()

# ---------------------------------------------------------------- app
file(GLOB APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(cagedeform ${APP_SOURCES})
target_link_libraries(cagedeform PRIVATE cagedeform_core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(cagedeform PRIVATE CAGEDEFORM_VERSION="${PROJECT_VERSION}")
if(CAGEDEFORM_HAVE_LEVELSET)
  target_link_libraries(cagedeform PRIVATE cagedeform_levelset)
endif()
# The CPU check runs before anything else and must itself run on any x86-64.
if(CAGEDEFORM_X86_64 AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/app/cpu_check.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64;-mtune=generic")
endif()
if(CAGEDEFORM_HAVE_EDITOR)
  target_link_libraries(cagedeform PRIVATE cagedeform_editor)
  target_compile_definitions(cagedeform PRIVATE CAGEDEFORM_HAVE_EDITOR=1)
endif()

# ---------------------------------------------------------------- install, package
include(packaging/Install.cmake)
if(CAGEDEFORM_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---------------------------------------------------------------- tests, benchmarks
enable_testing()
if(GTest_FOUND)
  add_subdirectory(tests)
endif()
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
