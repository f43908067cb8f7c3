cmake_minimum_required(VERSION 3.20)
project(appld_planner VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(APPLD_BUILD_TESTS "Build the GoogleTest suite and the consumer test" ON)
# tools/sanitize.sh builds the library and its tests a second time with sanitizers, e.g.
# -DAPPLD_SANITIZE=address,undefined or =thread. Every target gets the flags (added before
# any target exists) so that no uninstrumented project code calls into instrumented code.
set(APPLD_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...), empty for none")
if(APPLD_SANITIZE)
  add_compile_options(-fsanitize=${APPLD_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${APPLD_SANITIZE})
  if(APPLD_SANITIZE MATCHES "undefined")
    # A finding fails the run instead of scrolling past in the log.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(nlohmann_json 3.2 REQUIRED)

file(GLOB_RECURSE APPLD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/*.cpp)
add_library(appld_planner SHARED ${APPLD_SOURCES})
add_library(appld_planner::appld_planner ALIAS appld_planner)
target_include_directories(appld_planner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(appld_planner PRIVATE nlohmann_json::nlohmann_json)
# The one version: project(VERSION) reaches appld_version() here and the Python package
# metadata through scikit-build-core's regex provider (python/pyproject.toml).
target_compile_definitions(appld_planner PRIVATE APPLD_BUILDING_LIBRARY
                           APPLD_VERSION_STRING="${PROJECT_VERSION}")
target_compile_options(appld_planner PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
# The distance field's square roots never see a negative argument: without errno to set
# they vectorise (the results are the same correctly rounded ones).
set_source_files_properties(cpp/src/distance_field.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
set_target_properties(appld_planner PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
# The Python binding reads the C declarations it binds from next to the library.
configure_file(cpp/include/appld/appld.h ${CMAKE_CURRENT_BINARY_DIR}/appld.h COPYONLY)
set_target_properties(appld_planner PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
if(SKBUILD)
  # pip install python/: the library and its C header go inside the `appld` package.
  set_target_properties(appld_planner PROPERTIES INSTALL_RPATH "$ORIGIN")
  install(TARGETS appld_planner LIBRARY DESTINATION appld NAMELINK_SKIP)
  install(FILES cpp/include/appld/appld.h DESTINATION appld)
else()
  install(TARGETS appld_planner EXPORT appld_plannerTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY cpp/include/appld DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT appld_plannerTargets NAMESPACE appld_planner::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/appld_planner)
  configure_package_config_file(cmake/appld_plannerConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/appld_plannerConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/appld_planner)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/appld_plannerConfigVersion.cmake
    COMPATIBILITY SameMajorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/appld_plannerConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/appld_plannerConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/appld_planner)
endif()

if(APPLD_BUILD_TESTS AND NOT SKBUILD)
  enable_testing()
  find_package(GTest REQUIRED)
  # OpenCV's exact distance transform is the reference the library's own is tested and
  # benchmarked against.
  find_package(OpenCVImgproc REQUIRED)
  file(GLOB APPLD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/tests/test_*.cpp)
  add_executable(appld_tests ${APPLD_TESTS})
  target_include_directories(appld_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/tests)
  target_link_libraries(appld_tests PRIVATE appld_planner GTest::gtest GTest::gtest_main
                        OpenCVImgproc::OpenCVImgproc)
  target_compile_options(appld_tests PRIVATE -Wall -Wextra)
  include(GoogleTest)
  gtest_discover_tests(appld_tests DISCOVERY_TIMEOUT 60)

  add_test(NAME consumer_builds_against_installed_package
           COMMAND ${CMAKE_COMMAND}
             -DBUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}
             -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/examples/consumer
             -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_test
             -DSANITIZE=${APPLD_SANITIZE}
             -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/consumer_test.cmake)

  file(GLOB APPLD_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/bench/*.cpp)
  foreach(bench ${APPLD_BENCHES})
    get_filename_component(name ${bench} NAME_WE)
    add_executable(${name} ${bench})
    # Benchmarks time the library against the tests' straightforward references.
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/tests)
    target_link_libraries(${name} PRIVATE appld_planner OpenCVImgproc::OpenCVImgproc)
  endforeach()
endif()
