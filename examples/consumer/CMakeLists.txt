# A program built against an installed aerosens (docs/library.md):
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-consumer && build-consumer/aerosens_consumer SCENARIO.yaml
cmake_minimum_required(VERSION 3.25)
project(aerosens_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(aerosens 0.1 REQUIRED COMPONENTS core)
message(STATUS "aerosens ${aerosens_VERSION} from ${aerosens_DIR}")

add_executable(aerosens_consumer main.cc)
target_link_libraries(aerosens_consumer PRIVATE aerosens::core)
