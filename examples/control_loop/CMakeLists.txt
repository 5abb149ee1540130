# A real-time control loop against the installed SDK: a policy drives pick_place_gripper through
# vtla::ControlLoop at the task's rate (30 Hz) and the loop's timing statistics are printed.
# Needs an SDK built with VTLA_WITH_SIM (the simulated task).
cmake_minimum_required(VERSION 3.18)
project(vtla_control_loop LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Vtla REQUIRED)
find_package(Threads REQUIRED)
add_executable(control_loop control_loop.cpp)
target_link_libraries(control_loop PRIVATE vtla::vtla Threads::Threads)
