# A project that uses the installed niff package (tests/package/run.sh):
#   cmake -S tests/package -B BUILD -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.15)
project(niff_consumer LANGUAGES C)

find_package(niff 0.1 REQUIRED)

add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE niff::niff)
