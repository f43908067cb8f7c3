# An outside project using the installed library, as robot code would.
cmake_minimum_required(VERSION 3.20)
project(appld_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(appld_planner REQUIRED)
add_executable(appld_consumer main.cpp)
target_link_libraries(appld_consumer PRIVATE appld_planner::appld_planner)
set_target_properties(appld_consumer PROPERTIES BUILD_RPATH "${appld_planner_DIR}/../..")
