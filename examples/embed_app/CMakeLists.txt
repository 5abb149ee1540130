# A C++ application embedding the installed SDK: compose a variant, decode an action chunk.
cmake_minimum_required(VERSION 3.18)
project(vtla_embed_app LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Vtla REQUIRED)
add_executable(embed_app embed_app.cpp)
target_link_libraries(embed_app PRIVATE vtla::vtla)
